// Relative pose kinematics (9)-(20) against independent computations: central finite differences of
// d along joint motions, the paper's velocity equations (9)-(10) from the hands' twists, and the
// numerical twin of the analytic drift.
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include "duet/ik/relative_pose.hpp"
#include "duet/so3.hpp"
#include "ik_test_util.hpp"

namespace duet::ik {
namespace {

using test::duet_model;

struct Kin {
  const RobotModel& m = duet_model();
  RobotData data{m};
  RelativePoseKinematics kin{m, m.frame_id("r_ee"), m.frame_id("l_ee")};
  Kin(const Matrix3d& R_star, bool exact) {
    kin.set_R_star(R_star);
    kin.exact_orientation_map = exact;
  }
  const RelativePoseKinematics& at(const VectorXd& q, const VectorXd& qd) {
    forward_kinematics(m, data, q, qd);
    kin.compute(m, data, qd);
    return kin;
  }
};

// R* near the relative rotation of q, so that d_o is a moderate rotation (~0.3 rad) and the exact map
// differs clearly from the small-angle one
Matrix3d nearby_R_star(Kin& k, const VectorXd& q, test::Random& rnd) {
  const auto& rel = k.at(q, VectorXd::Zero(q.size()));
  const Matrix3d R_AB = rel.X_WA().linear().transpose() * rel.X_WB().linear();
  return R_AB * so3::exp(rnd.vec3(0.3));
}

TEST(RelativePose, VelocityFromXminusYMatchesFiniteDifferenceOfD) {
  test::Random rnd(7);
  const RobotModel& m = duet_model();
  const double eps = 1e-6;
  double worst = 0.0;
  for (int sample = 0; sample < 30; ++sample) {
    const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 1.0);
    Kin k(Matrix3d::Identity(), true);
    k.kin.set_R_star(nearby_R_star(k, q, rnd));
    const Vector6d d_dot = k.at(q, qd).d_dot();
    Vector6d rows_qd = k.kin.rows() * qd;
    const Vector6d d_plus = k.at(q + eps * qd, qd).d();
    const Vector6d d_minus = k.at(q - eps * qd, qd).d();
    const Vector6d fd = (d_plus - d_minus) / (2 * eps);
    const double scale = std::max(1.0, fd.norm());
    worst = std::max(worst, (d_dot - fd).norm() / scale);
    worst = std::max(worst, (rows_qd - fd).norm() / scale);
  }
  EXPECT_LT(worst, 5e-9);  // observed 4e-10 (SPEC asks 1e-6)
}

TEST(RelativePose, SmallAngleMapIsWrongAwayFromTheTarget) {
  // the same check with the small-angle rows G = diag(I, R*ᵀ) fails at d_o ~ 0.3 rad: the exact map
  // is needed there (and agrees with it at d_o = 0)
  test::Random rnd(8);
  const RobotModel& m = duet_model();
  const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 1.0);
  Kin k(Matrix3d::Identity(), false);
  k.kin.set_R_star(nearby_R_star(k, q, rnd));
  const Vector6d approx = k.at(q, qd).rows() * qd;
  const Vector6d exact = k.kin.d_dot();
  EXPECT_GT((approx - exact).tail<3>().norm(), 1e-3 * exact.tail<3>().norm());
  // at d_o = 0 both maps coincide
  const Matrix3d R_AB = k.kin.X_WA().linear().transpose() * k.kin.X_WB().linear();
  k.kin.set_R_star(R_AB);
  const Vector6d approx0 = k.at(q, qd).rows() * qd;
  EXPECT_LT((approx0 - k.kin.d_dot()).norm(), 1e-12 * std::max(1.0, approx0.norm()));
}

TEST(RelativePose, TorsoDoesNotMoveRelativePose) {
  test::Random rnd(9);
  const RobotModel& m = duet_model();
  double worst = 0.0;
  for (int sample = 0; sample < 30; ++sample) {
    Kin k(Matrix3d::Identity(), true);
    const auto& rel = k.at(rnd.q(m), rnd.vector(m.nv(), 1.0));
    worst = std::max(worst, rel.XmY().leftCols(3).cwiseAbs().maxCoeff());
    worst = std::max(worst, rel.rows().leftCols(3).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);  // observed 4e-16
}

TEST(RelativePose, XminusYGivesTheRelativeTwistOfEquations9And10) {
  // (19) against (9)-(10) written with the hands' own twists
  test::Random rnd(10);
  const RobotModel& m = duet_model();
  double worst = 0.0;
  for (int sample = 0; sample < 30; ++sample) {
    Kin k(Matrix3d::Identity(), true);
    const VectorXd qd = rnd.vector(m.nv(), 1.0);
    const auto& rel = k.at(rnd.q(m), qd);
    const Matrix3d R_A = rel.X_WA().linear();
    const Vector3d r = rel.X_WB().translation() - rel.X_WA().translation();
    const Vector3d v_A = rel.V_WA().head<3>(), w_A = rel.V_WA().tail<3>();
    const Vector3d v_B = rel.V_WB().head<3>(), w_B = rel.V_WB().tail<3>();
    Vector6d expected;
    expected.head<3>() = R_A.transpose() * (v_B - v_A - w_A.cross(r));  // (9)
    expected.tail<3>() = R_A.transpose() * (w_B - w_A);                 // (10)
    worst = std::max(worst, (rel.XmY() * qd - expected).norm());
    worst = std::max(worst, (rel.relative_velocity() - expected).norm());
  }
  EXPECT_LT(worst, 2e-14);  // observed 2e-15
}

TEST(RelativePose, AnalyticDriftMatchesSecondFiniteDifferenceOfD) {
  // d̈ along q(t) = q + t q̇ (q̈ = 0) is the drift of the rows
  test::Random rnd(11);
  const RobotModel& m = duet_model();
  const double eps = 1e-4;
  double worst = 0.0;
  for (int sample = 0; sample < 30; ++sample) {
    const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 1.0);
    Kin k(Matrix3d::Identity(), true);
    k.kin.set_R_star(nearby_R_star(k, q, rnd));
    const Vector6d drift = k.at(q, qd).drift();
    const Vector6d d0 = k.kin.d();
    const Vector6d dp = k.at(q + eps * qd, qd).d(), dm = k.at(q - eps * qd, qd).d();
    const Vector6d fd = (dp - 2 * d0 + dm) / (eps * eps);
    worst = std::max(worst, (drift - fd).norm() / std::max(1.0, fd.norm()));
  }
  EXPECT_LT(worst, 1e-6);  // observed 1e-7: O(eps²) truncation and roundoff/eps²
}

TEST(RelativePose, AnalyticDriftMatchesNumericalDifferentiation) {
  // (Ẋ − Ẏ) q̇ analytic vs the paper's numerical differentiation, both orientation maps
  test::Random rnd(12);
  const RobotModel& m = duet_model();
  RobotData scratch(m);
  VectorXd q_scratch(m.nv());
  double worst_rel = 0.0, worst_drift = 0.0;
  for (bool exact : {true, false}) {
    for (int sample = 0; sample < 30; ++sample) {
      const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 1.5);
      Kin k(Matrix3d::Identity(), exact), twin(Matrix3d::Identity(), exact);
      const Matrix3d R_star = nearby_R_star(k, q, rnd);
      k.kin.set_R_star(R_star);
      twin.kin.set_R_star(R_star);
      const auto& rel = k.at(q, qd);
      Vector6d rel_drift, drift;
      relative_drift_numeric(m, scratch, twin.kin, q, qd, q_scratch, rel_drift, drift);
      worst_rel = std::max(worst_rel, (rel.relative_drift() - rel_drift).norm() / std::max(1.0, rel_drift.norm()));
      worst_drift = std::max(worst_drift, (rel.drift() - drift).norm() / std::max(1.0, drift.norm()));
    }
  }
  EXPECT_LT(worst_rel, 5e-9);  // observed 3e-10
  EXPECT_LT(worst_drift, 5e-9);  // observed 5e-10
}

TEST(RelativePose, LeftJacobianInverseDerivativeMatchesFiniteDifference) {
  test::Random rnd(13);
  const double eps = 1e-6;
  double worst = 0.0;
  for (double scale : {1e-6, 1e-3, 0.1, 0.45, 0.55, 1.5, 2.8}) {
    for (int sample = 0; sample < 20; ++sample) {
      Vector3d phi = rnd.vec3(1.0).normalized() * scale;
      const Vector3d phi_dot = rnd.vec3(1.0);
      const Matrix3d fd = (so3::left_jacobian_inverse(phi + eps * phi_dot) -
                           so3::left_jacobian_inverse(phi - eps * phi_dot)) / (2 * eps);
      worst = std::max(worst, (left_jacobian_inverse_derivative(phi, phi_dot) - fd).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 3e-9);  // observed 3e-10
}

}  // namespace
}  // namespace duet::ik
