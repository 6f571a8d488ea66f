// The bimanual methods other than the paper's (bimanual_ik.hpp, nullspace.hpp, docs/comparison.md),
// each against an independent computation: the task-priority closed form against a null-space
// basis from an SVD, its projectors' algebra, its damping against the singular values; the velocity
// box against the kinematics one step later and in the IK's rows 0-5; hierarchical's level 2 against
// level 1 solved alone.
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <numbers>

#include "duet/ik/bimanual_ik.hpp"
#include "duet/ik/constraints.hpp"
#include "duet/ik/nullspace.hpp"
#include "duet/ik/relative_pose.hpp"
#include "ik_test_util.hpp"

namespace duet::ik {
namespace {

using test::duet_model;
constexpr double kPi = std::numbers::pi;

struct Kin {
  const RobotModel& m = duet_model();
  RobotData data{m};
  RelativePoseKinematics kin{m, m.frame_id("r_ee"), m.frame_id("l_ee")};
  const RelativePoseKinematics& at(const VectorXd& q, const VectorXd& qd) {
    forward_kinematics(m, data, q, qd);
    kin.compute(m, data, qd);
    return kin;
  }
};

// the orthonormal basis of J's null space (n × (n − rank)) from a full SVD
MatrixXd null_basis(const MatrixXd& J) {
  Eigen::JacobiSVD<MatrixXd> svd(J, Eigen::ComputeFullV);
  const Eigen::Index r = svd.rank();
  return svd.matrixV().rightCols(J.cols() - r);
}

// ---- nullspace -----------------------------------------------------------------------------------

// Away from singularities (no damping): q̈ meets the relative task exactly and is, among those, the
// least-squares solution of the primary hand's task of least norm: q̈ = J1⁺b1 + Z (J2 Z)⁺ (b2 − J2 J1⁺b1)
// with Z an orthonormal basis of null(J1) from an SVD (a second, independent construction).
TEST(Nullspace, MatchesTheLexicographicSolutionOfANullSpaceBasis) {
  Kin k;
  test::Random rnd(7);
  NullspaceHierarchy h(k.m.nv());
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd q = rnd.q(k.m), qd = rnd.vector(k.m.nv(), 0.5);
    const RelativePoseKinematics& kin = k.at(q, qd);
    const Matrix6Xd J1 = kin.rows(), J2 = kin.J_A();
    const Vector6d b1 = rnd.vector(6, 2.0), b2 = rnd.vector(6, 2.0);
    h.solve(J1, b1, J2, b2, VectorXd::Zero(k.m.nv()));
    ASSERT_EQ(h.lambda1(), 0.0) << "trial " << trial << ": a random posture near a singularity";
    ASSERT_EQ(h.lambda2(), 0.0);

    const MatrixXd Z = null_basis(J1);
    const VectorXd q1 = MatrixXd(J1).jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(VectorXd(b1));
    const MatrixXd J2Z = J2 * Z;
    const VectorXd z = J2Z.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(VectorXd(b2 - J2 * q1));
    const VectorXd expected = q1 + Z * z;
    // observed: ≤ 1e-13 relative
    EXPECT_LT((J1 * h.qdd() - b1).norm(), 1e-12 * (1.0 + b1.norm()));
    EXPECT_LT((h.qdd() - expected).norm(), 1e-12 * (1.0 + expected.norm())) << "trial " << trial;
  }
}

// N1 and N12 are orthogonal projectors onto null(J1) and null(J1) ∩ null(J2); the posture enters as
// its orthogonal projection onto that intersection (checked against an SVD of [J1; J2]).
TEST(Nullspace, ProjectorsAreOrthogonalProjectorsOntoTheNullSpaces) {
  Kin k;
  test::Random rnd(11);
  NullspaceHierarchy h(k.m.nv());
  const int n = k.m.nv();
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd q = rnd.q(k.m), qd = rnd.vector(n, 0.5);
    const RelativePoseKinematics& kin = k.at(q, qd);
    const Matrix6Xd J1 = kin.rows(), J2 = kin.J_A();
    const Vector6d b1 = rnd.vector(6, 1.0), b2 = rnd.vector(6, 1.0);
    const VectorXd qdd0 = rnd.vector(n, 3.0);
    h.solve(J1, b1, J2, b2, VectorXd::Zero(n));
    const VectorXd without = h.qdd();
    h.solve(J1, b1, J2, b2, qdd0);
    const MatrixXd& N1 = h.N1();
    const MatrixXd& N12 = h.N12();
    EXPECT_LT((N1 * N1 - N1).norm(), 1e-9);
    EXPECT_LT((N1 - N1.transpose()).norm(), 1e-9);
    EXPECT_LT((J1 * N1).norm(), 1e-9);
    EXPECT_LT((N12 * N12 - N12).norm(), 1e-8);
    EXPECT_LT((J1 * N12).norm(), 1e-9);
    EXPECT_LT((J2 * N12).norm(), 1e-8);
    MatrixXd J12(12, n);
    J12 << J1, J2;
    const MatrixXd Z12 = null_basis(J12);
    const VectorXd projected = Z12 * (Z12.transpose() * qdd0);
    EXPECT_LT((h.qdd() - without - projected).norm(), 1e-8 * (1.0 + qdd0.norm()));
  }
}

// Below the threshold the inverse is Jᵀ(JJᵀ + λ²I)⁻¹ with λ² = λ_max²(1 − (σ_min/ε)²): checked through
// the SVD, J# = V diag(σ/(σ² + λ²)) Uᵀ, on a Jacobian scaled until σ_min < ε.
TEST(Nullspace, DampsBelowTheThresholdAsTheSingularValuesSay) {
  Kin k;
  test::Random rnd(3);
  NullspaceHierarchy h(k.m.nv());
  h.damping = 0.1;
  h.threshold = 0.05;
  const RelativePoseKinematics& kin = k.at(rnd.q(k.m), VectorXd::Zero(k.m.nv()));
  Eigen::JacobiSVD<MatrixXd> svd0(MatrixXd(kin.rows()));
  const double scale = 0.5 * h.threshold / svd0.singularValues()[5];  // σ_min = ε/2
  const Matrix6Xd J1 = scale * kin.rows();
  const Vector6d b1 = rnd.vector(6, 1.0);
  h.solve(J1, b1, kin.J_A(), Vector6d::Zero(), VectorXd::Zero(k.m.nv()));
  const double lambda2 = h.damping * h.damping * (1.0 - 0.25);
  EXPECT_NEAR(h.lambda1() * h.lambda1(), lambda2, 1e-12);
  Eigen::JacobiSVD<MatrixXd> svd(MatrixXd(J1), Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VectorXd s = svd.singularValues();
  const VectorXd shrink = s.array() / (s.array().square() + lambda2);
  const MatrixXd expected = svd.matrixV() * shrink.asDiagonal() * svd.matrixU().transpose();
  EXPECT_LT((MatrixXd(h.J1_inverse()) - expected).norm(), 1e-9 * expected.norm());
}

// The clamping loop: every joint ends inside its bounds, the clamped ones on them, and the free ones
// still meet the relative task exactly when the free columns keep J1's rank.
TEST(Nullspace, ClampingLoopKeepsTheBoundsAndTheFirstTaskOnTheFreeJoints) {
  Kin k;
  test::Random rnd(5);
  const int n = k.m.nv();
  NullspaceHierarchy h(n);
  const RelativePoseKinematics& kin = k.at(rnd.q(k.m), rnd.vector(n, 0.5));
  const Matrix6Xd J1 = kin.rows(), J2 = kin.J_A();
  const Vector6d b1 = rnd.vector(6, 2.0), b2 = rnd.vector(6, 20.0);
  h.solve(J1, b1, J2, b2, VectorXd::Zero(n));
  // bounds that cut the unclamped answer on the right arm's wrist pitch and roll
  VectorXd lb = VectorXd::Constant(n, -1e9), ub = VectorXd::Constant(n, 1e9);
  for (const int i : {9, 10}) {
    lb[i] = h.qdd()[i] - 1.0 - std::abs(h.qdd()[i]);
    ub[i] = 0.5 * (lb[i] + h.qdd()[i]);
  }
  h.solve_clamped(J1, b1, J2, b2, VectorXd::Zero(n), lb, ub);
  ASSERT_GE(h.clamped_joints(), 2);
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(h.qdd()[i], lb[i]);
    EXPECT_LE(h.qdd()[i], ub[i]);
  }
  EXPECT_EQ(h.qdd()[9], ub[9]);
  EXPECT_EQ(h.qdd()[10], ub[10]);
  EXPECT_LT((J1 * h.qdd() - b1).norm(), 1e-7 * (1.0 + b1.norm()));
}

// T-N by saturation: M q̈ ends inside [l, u] where it left it, unchanged where it did not.
TEST(Nullspace, SaturationMapsTheTorqueBackInsideTheCurve) {
  Kin k;
  test::Random rnd(9);
  const int n = k.m.nv();
  NullspaceHierarchy h(n);
  const VectorXd q = rnd.q(k.m);
  crba(k.m, k.data, q);
  const MatrixXd M = k.data.M;
  const RelativePoseKinematics& kin = k.at(q, VectorXd::Zero(n));
  h.solve(kin.rows(), rnd.vector(6, 5.0), kin.J_A(), rnd.vector(6, 50.0), VectorXd::Zero(n));
  const VectorXd y = M * h.qdd();
  VectorXd l = y.array() - 1.0, u = y.array() + 1.0;
  l[7] = y[7] + 0.5;  // the elbow's torque above its curve's lower side... below its lower bound
  u[9] = y[9] - 0.5;  // the wrist's above its upper bound
  const VectorXd free = VectorXd::Constant(n, 1e9);
  h.saturate(M, l, u, -free, free);
  const VectorXd y2 = M * h.qdd();
  EXPECT_EQ(h.saturated_rows(), 2);
  EXPECT_NEAR(y2[7], l[7], 1e-9);
  EXPECT_NEAR(y2[9], u[9], 1e-9);
  for (int i = 0; i < n; ++i)
    if (i != 7 && i != 9) EXPECT_NEAR(y2[i], y[i], 1e-9);
}

// ---- velocity box ---------------------------------------------------------------------------------

// A q̈ on the box's upper rows gives, one step later (FK at the integrated state), ḋ⁺ = λ(d_high − d)
// up to the step's O(Δt²) (Δt = 1e-5 here).
TEST(VelocityBox, RowsBoundTheRelativeVelocityOneStepAhead) {
  Kin k;
  test::Random rnd(13);
  const int n = k.m.nv();
  const VectorXd q = rnd.q(k.m), qd = rnd.vector(n, 0.3);
  const RelativePoseKinematics& kin = k.at(q, qd);
  VelocityBoxRows box(n);
  box.lambda = 20.0;
  box.dt = 1e-5;
  const Vector6d d = kin.d(), d_dot = kin.d_dot(), drift = kin.drift();  // kin moves on below
  const Vector6d d_low = d.array() - 0.01, d_high = d.array() + 0.02;
  box.compute(kin, d_low, d_high);
  // the least-norm q̈ on the upper bounds
  const MatrixXd A = box.A();
  const VectorXd qdd = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(VectorXd(box.upper()));
  const VectorXd q1 = q + box.dt * qd + 0.5 * box.dt * box.dt * qdd, qd1 = qd + box.dt * qdd;
  const Vector6d d_dot_next = k.at(q1, qd1).d_dot();
  const Vector6d expected = box.lambda * (d_high - d);
  // observed 1.8e-5 relative (the O(Δt²) of the step)
  EXPECT_LT((d_dot_next - expected).cwiseAbs().maxCoeff(), 2e-4 * expected.cwiseAbs().maxCoeff());
  // and the lower rows the mirror
  EXPECT_LT(((box.lower() + drift) * box.dt + d_dot + box.lambda * (d - d_low)).norm(), 1e-9);
}

HandTargets reach_far(const Isometry3d& X_home, double t);

// In the IK, velocity_box's rows are rows 0-5 of the QP (the band's place), equal to VelocityBoxRows
// built here from the cycle's state and the band, and the solved q̈ obeys them.
TEST(VelocityBox, TheIKSolvesWithTheBoxInTheBandsRows) {
  const RobotModel& m = duet_model();
  IKSettings s;
  s.mode = Mode::VelocityBox;
  BimanualIK ik(m, s);
  ik.reset(test::home_q());
  const Isometry3d X_home = ik.X_ref_primary();
  Kin k;
  k.kin.set_R_star(ik.relative_target().linear());
  VelocityBoxRows box(m.nv());
  box.lambda = s.velocity_box_gain;
  box.dt = s.dt;
  int binding = 0;
  for (int c = 0; c < 1200; ++c) {
    const VectorXd q = ik.q_ref(), qd = ik.qd_ref();
    const Vector6d d_low = ik.d_low(), d_high = ik.d_high();
    const CycleReport& r = ik.step(reach_far(X_home, c * 1e-3));
    if (c % 100 != 99 || r.outcome != CycleOutcome::Solved) continue;
    box.compute(k.at(q, qd), d_low, d_high);
    const qp::Problem& p = ik.problem();
    const int row = ik.layout().places().front().offset;
    EXPECT_LT((p.C.middleRows(row, 6) - box.A()).norm(), 1e-12 * (1.0 + box.A().norm())) << "cycle " << c;
    EXPECT_LT((p.l.segment(row, 6) - box.lower()).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + box.lower().norm()));
    EXPECT_LT((p.u.segment(row, 6) - box.upper()).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + box.upper().norm()));
    const Vector6d y = box.A() * ik.qdd_ref();
    const double slack = 1e-6 * (1.0 + box.upper().cwiseAbs().maxCoeff());
    EXPECT_TRUE((y.array() >= box.lower().array() - slack).all() && (y.array() <= box.upper().array() + slack).all())
        << "cycle " << c;
    binding += ((y - box.upper()).cwiseAbs().minCoeff() < slack) || ((y - box.lower()).cwiseAbs().minCoeff() < slack);
  }
  EXPECT_GT(binding, 0) << "the box never bound: the test proves less";
}

// ---- hierarchical and weighted ---------------------------------------------------------------------

HandTargets reach_far(const Isometry3d& X_home, double t) {  // out of the workspace within 1 s
  HandTargets h;
  h.X_des_primary = X_home;
  h.X_des_primary.translation() += Vector3d(0.5 * std::min(1.0, t), -0.2 * std::min(1.0, t), 0.1);
  return h;
}

// Level 2 does not degrade level 1: the relative task's residual ‖R q̈ − b‖² of the IK's q̈ is level 1's
// optimum, level 1 solved alone here (the same T-N rows and joint-limit bounds, its own solver), up
// to what the level-2 tolerance allows, (√f1 + √6 tol)². From cycle 700 a spring pulls the relative
// target 10 m away, so that the limits bind and level 1's optimum is not zero.
TEST(Hierarchical, LevelTwoKeepsTheLevelOneOptimum) {
  const RobotModel& m = duet_model();
  IKSettings s;
  s.mode = Mode::Hierarchical;
  BimanualIK ik(m, s);
  ik.reset(test::home_q());
  const Isometry3d X_home = ik.X_ref_primary();
  Kin k;
  k.kin.set_R_star(ik.relative_target().linear());
  qp::Solver level1(m.nv(), ik.layout().rows());
  const double tol = s.hierarchy_tolerance;
  int checked = 0, binding = 0;
  for (int c = 0; c < 1500; ++c) {
    if (c == 700) ik.set_spring((Vector6d() << 1e4, 0, 0, 0, 0, 0).finished(), Vector6d::Constant(1e3));
    const VectorXd q = ik.q_ref(), qd = ik.qd_ref(), qdd_pre = ik.qdd_ref();
    const CycleReport& r = ik.step(reach_far(X_home, c * 1e-3));
    ASSERT_NE(r.outcome, CycleOutcome::Held);
    if (c % 50 != 49) continue;
    // level 1 alone from the problem the IK solved (its rows 6.. and bounds) at the cycle's state
    const RelativePoseKinematics& kin = k.at(q, qd);
    Vector6d d_star_spring = Vector6d::Zero();
    d_star_spring.head<3>() = ik.relative_target().translation();
    d_star_spring += ik.spring_force().cwiseQuotient(ik.settings().spring_k);
    const Vector6d b = relative_task_target(kin.d(), kin.d_dot(), kin.drift(), d_star_spring, s.K, s.D);
    qp::Problem p1 = ik.problem();
    const Matrix6Xd R = kin.rows();
    p1.H = R.transpose() * R;
    p1.H.diagonal().array() += s.hierarchy_regularization;
    p1.g = -R.transpose() * b - s.hierarchy_regularization * qdd_pre;
    p1.C.topRows(6).setZero();
    p1.l.head(6).setConstant(-qp::kInf);
    p1.u.head(6).setConstant(qp::kInf);
    const qp::Result& r1 = level1.solve(p1);
    ASSERT_EQ(r1.status, qp::Status::Optimal);
    const double f1 = (R * r1.x - b).squaredNorm(), f2 = (R * ik.qdd_ref() - b).squaredNorm();
    const double allowed = std::pow(std::sqrt(f1) + std::sqrt(6.0) * tol, 2);
    EXPECT_LE(f2, allowed * (1.0 + 1e-9)) << "cycle " << c << ": f1 " << f1;
    // the two solves of level 1 agree to ~3e-13 of ‖b‖ (observed): R q̈ within tol of either
    const double solver_gap = 1e-11 * (1.0 + b.cwiseAbs().maxCoeff());
    EXPECT_LE((R * ik.qdd_ref() - R * r1.x).cwiseAbs().maxCoeff(), tol + solver_gap) << "cycle " << c;
    binding += f1 > 1.0;
    ++checked;
  }
  EXPECT_EQ(checked, 30);
  EXPECT_GT(binding, 5) << "the limits never kept level 1 from its target: the test proves less";
}

// ik.weights.relative adds RᵀW R to H and −RᵀW b to g, R = G(X − Y), b the relative task (the
// objective built twice, with and without the weight, at the same state)
TEST(Weighted, RelativeWeightAddsTheRelativeTaskToTheObjective) {
  const RobotModel& m = duet_model();
  IKSettings s;
  s.mode = Mode::Task;
  {
    BimanualIK probe(m, s);  // T of the home posture, so that the perturbed start is off d*
    probe.reset(test::home_q());
    s.relative_target = probe.relative_target();
  }
  BimanualIK plain(m, s);
  s.W_relative = (Vector6d() << 10, 20, 30, 1, 2, 3).finished();
  BimanualIK weighted(m, s);
  test::Random rnd(17);
  const VectorXd q0 = test::home_q() + 0.05 * rnd.vector(m.nv(), 1.0);
  plain.reset(q0);
  weighted.reset(q0);
  HandTargets h = reach_far(plain.X_ref_primary(), 0.5);
  plain.step(h);
  weighted.step(h);
  Kin k;
  k.kin.set_R_star(plain.relative_target().linear());
  const RelativePoseKinematics& kin = k.at(q0, VectorXd::Zero(m.nv()));
  Vector6d d_star = Vector6d::Zero();
  d_star.head<3>() = plain.relative_target().translation();
  const Vector6d b = relative_task_target(kin.d(), kin.d_dot(), kin.drift(), d_star, s.K, s.D);
  const Matrix6Xd R = kin.rows();
  const MatrixXd dH = R.transpose() * s.W_relative.asDiagonal() * R;
  const VectorXd dg = -R.transpose() * s.W_relative.asDiagonal() * b;
  EXPECT_LT((weighted.problem().H - plain.problem().H - dH).norm(), 1e-9 * (1.0 + dH.norm()));
  EXPECT_LT((weighted.problem().g - plain.problem().g - dg).norm(), 1e-9 * (1.0 + dg.norm()));
  EXPECT_GT(dg.norm(), 1e-3);  // the start is off the relative target: the term is not zero
}

}  // namespace
}  // namespace duet::ik
