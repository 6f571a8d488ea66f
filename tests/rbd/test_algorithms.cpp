// The rigid-body algorithms against independent computations: finite differences of poses and
// Jacobians, M rebuilt from RNEA columns, the power balance of the kinetic energy, and a held joint
// against the same joint made active.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "duet/robot_model.hpp"
#include "rbd_test_util.hpp"

namespace duet {
namespace {

using test::RandomState;

// rotation vector of R (log map of SO(3))
Vector3d log_so3(const Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

class Algorithms : public ::testing::TestWithParam<const char*> {
 protected:
  RobotModel model() const {
    return std::string(GetParam()) == "tree" ? test::tree_model() : test::chain_model();
  }
  std::vector<int> frames(const RobotModel& m) const {
    std::vector<int> ids;
    for (const auto& f : m.frames()) ids.push_back(m.frame_id(f.name));
    return ids;
  }
};

TEST_P(Algorithms, JacobianMatchesFiniteDifferenceOfFramePoses) {
  const RobotModel m = model();
  RobotData data(m), data_p(m), data_m(m);
  RandomState rs(11);
  const double eps = 1e-6;
  double worst = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(m), v = VectorXd::Zero(m.nv());
    forward_kinematics(m, data, q, v);
    for (int frame : frames(m)) {
      Matrix6Xd J(6, m.nv());
      frame_jacobian(m, data, frame, J);
      for (int j = 0; j < m.nv(); ++j) {
        VectorXd qp = q, qm = q;
        qp[j] += eps;
        qm[j] -= eps;
        forward_kinematics(m, data_p, qp, v);
        forward_kinematics(m, data_m, qm, v);
        const Isometry3d Xp = frame_pose(m, data_p, frame), Xm = frame_pose(m, data_m, frame);
        Vector6d fd;
        fd.head<3>() = (Xp.translation() - Xm.translation()) / (2 * eps);
        fd.tail<3>() = log_so3(Xp.linear() * Xm.linear().transpose()) / (2 * eps);
        worst = std::max(worst, (J.col(j) - fd).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LT(worst, 3e-9);  // central difference: O(eps²) + roundoff 1e-16/eps; observed 2.3e-10
}

TEST_P(Algorithms, FrameVelocityIsJacobianTimesV) {
  const RobotModel m = model();
  RobotData data(m);
  RandomState rs(12);
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(m), v = rs.vec(m.nv());
    forward_kinematics(m, data, q, v);
    for (int frame : frames(m)) {
      Matrix6Xd J(6, m.nv());
      frame_jacobian(m, data, frame, J);
      EXPECT_LT((frame_velocity(m, data, frame) - J * v).cwiseAbs().maxCoeff(), 1e-13);
    }
  }
}

TEST_P(Algorithms, AccelerationBiasMatchesFiniteDifferenceOfJacobianAlongV) {
  const RobotModel m = model();
  RobotData data(m), data_p(m), data_m(m);
  RandomState rs(13);
  const double eps = 1e-6;
  double worst = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(m), v = rs.vec(m.nv());
    forward_kinematics(m, data, q, v);
    forward_kinematics(m, data_p, q + eps * v, v);
    forward_kinematics(m, data_m, q - eps * v, v);
    for (int frame : frames(m)) {
      Matrix6Xd Jp(6, m.nv()), Jm(6, m.nv());
      frame_jacobian(m, data_p, frame, Jp);
      frame_jacobian(m, data_m, frame, Jm);
      const Vector6d fd = (Jp - Jm) * v / (2 * eps);  // d/dt (J v) at q̈ = 0
      const Vector6d bias = frame_acceleration_bias(m, data, frame);
      worst = std::max(worst, (bias - fd).cwiseAbs().maxCoeff() / (1.0 + fd.norm()));
    }
  }
  EXPECT_LT(worst, 2e-9);  // observed 1.9e-10
}

TEST_P(Algorithms, MassMatrixEqualsRneaColumns) {
  const RobotModel m = model();
  RobotData data(m);
  RandomState rs(14);
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(m), v = rs.vec(m.nv());
    crba(m, data, q);
    nonlinear_effects(m, data, q, v);
    MatrixXd M_rnea(m.nv(), m.nv());
    for (int j = 0; j < m.nv(); ++j) {
      rnea(m, data, q, v, VectorXd::Unit(m.nv(), j));
      M_rnea.col(j) = data.tau - data.h;
    }
    EXPECT_LT((data.M - M_rnea).cwiseAbs().maxCoeff(), 2e-14 * (1.0 + data.M.norm()));  // observed 1.5e-15
    EXPECT_LT((data.M - data.M.transpose()).cwiseAbs().maxCoeff(), 1e-15 * data.M.norm());
    EXPECT_GT(data.M.llt().matrixL().toDenseMatrix().diagonal().minCoeff(), 0.0);  // positive definite
  }
}

TEST_P(Algorithms, NonlinearEffectsEqualRneaAtZeroAcceleration) {
  const RobotModel m = model();
  RobotData data(m);
  RandomState rs(15);
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(m), v = rs.vec(m.nv());
    nonlinear_effects(m, data, q, v);
    rnea(m, data, q, v, VectorXd::Zero(m.nv()));
    EXPECT_LT((data.h - data.tau).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + data.h.norm()));
  }
}

// Power balance with τ = 0: q̈ = −M⁻¹h, and along that motion d/dt (½ vᵀ M v) = −vᵀ g(q) with g = h(q, 0).
// This tests the Coriolis part of h (Ṁ − 2C skew) against crba's M, by a central difference in time.
TEST_P(Algorithms, KineticEnergyRateEqualsGravityPower) {
  const RobotModel m = model();
  RobotData data(m);
  RandomState rs(16);
  const double dt = 1e-6;
  double worst = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(m), v = rs.vec(m.nv());
    crba(m, data, q);
    nonlinear_effects(m, data, q, v);
    const VectorXd qdd = -data.M.llt().solve(data.h);
    nonlinear_effects(m, data, q, VectorXd::Zero(m.nv()));
    const double power = -v.dot(data.h);
    auto kinetic = [&](const VectorXd& qq, const VectorXd& vv) {
      crba(m, data, qq);
      return 0.5 * vv.dot(data.M * vv);
    };
    const double rate = (kinetic(q + dt * v, v + dt * qdd) - kinetic(q - dt * v, v - dt * qdd)) / (2 * dt);
    worst = std::max(worst, std::abs(rate - power) / (1.0 + std::abs(power)));
  }
  EXPECT_LT(worst, 5e-9);  // observed 4.5e-10
}

// Gravity torques are the gradient of the potential energy −Σ m gᵀ c (c from the bodies' frames).
TEST_P(Algorithms, GravityTorqueIsPotentialEnergyGradient) {
  const RobotModel m = model();
  RobotData data(m);
  RandomState rs(17);
  auto potential = [&](const VectorXd& q) {
    forward_kinematics(m, data, q, VectorXd::Zero(m.nv()));
    double U = 0.0;
    for (const auto& body : m.bodies()) {
      const Isometry3d& X = frame_pose(m, data, m.frame_id(body.link));  // the link's frame is the body's
      U -= body.mass * m.gravity.dot(X * body.c_B);
    }
    return U;
  };
  const double eps = 1e-6;
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(m);
    nonlinear_effects(m, data, q, VectorXd::Zero(m.nv()));
    const VectorXd g = data.h;
    for (int j = 0; j < m.nv(); ++j) {
      const VectorXd e = eps * VectorXd::Unit(m.nv(), j);
      EXPECT_NEAR(g[j], (potential(q + e) - potential(q - e)) / (2 * eps), 1e-7 * (1.0 + g.norm()));  // observed 8.5e-9 (1 + norm)
    }
  }
}

// The base wrench A q̈ + b is the rate of the robot's spatial momentum about W's origin plus its
// weight's wrench (the root's included): a second implementation from the frames, the momentum
// differentiated centrally along q(t) = q + vt + ½q̈t².
TEST_P(Algorithms, BaseWrenchIsTheRateOfMomentumPlusTheWeight) {
  const RobotModel m = model();
  RobotData data(m);
  RandomState rs(18);
  const Vector3d g_up = -m.gravity;
  auto momentum = [&](const VectorXd& q, const VectorXd& v) {
    forward_kinematics(m, data, q, v);
    Vector6d h = Vector6d::Zero();
    for (const auto& body : m.bodies()) {
      const int f = m.frame_id(body.link);
      const Isometry3d& X = frame_pose(m, data, f);
      const Vector6d V = frame_velocity(m, data, f);
      const Vector3d c = X * body.c_B, w = V.tail<3>();
      const Vector3d p = body.mass * (V.head<3>() + w.cross(c - X.translation()));
      h.head<3>() += p;
      h.tail<3>() += c.cross(p) + X.linear() * body.I_C_B * X.linear().transpose() * w;
    }
    return h;
  };
  auto weight = [&](const VectorXd& q) {
    forward_kinematics(m, data, q, VectorXd::Zero(m.nv()));
    Vector6d w;
    w << m.root().mass * g_up, m.root().c_B.cross(m.root().mass * g_up);
    for (const auto& body : m.bodies()) {
      const Vector3d c = frame_pose(m, data, m.frame_id(body.link)) * body.c_B;
      w.head<3>() += body.mass * g_up;
      w.tail<3>() += c.cross(body.mass * g_up);
    }
    return w;
  };
  const double dt = 1e-6;
  Matrix6Xd A(6, m.nv());
  Vector6d b;
  double worst = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(m), v = rs.vec(m.nv()), a = rs.vec(m.nv());
    base_wrench(m, data, q, v, A, b);
    const Vector6d f = A * a + b;
    const Vector6d rate = (momentum(q + dt * v + 0.5 * dt * dt * a, v + dt * a) -
                           momentum(q - dt * v + 0.5 * dt * dt * a, v - dt * a)) / (2 * dt);
    const Vector6d expected = rate + weight(q);
    worst = std::max(worst, (f - expected).cwiseAbs().maxCoeff() / (1.0 + expected.norm()));
    // after the call data.M and data.h are crba's and nonlinear_effects' at (q, v)
    RobotData fresh(m);
    crba(m, fresh, q);
    nonlinear_effects(m, fresh, q, v);
    EXPECT_EQ((data.M - fresh.M).norm(), 0.0);
    EXPECT_EQ((data.h - fresh.h).norm(), 0.0);
  }
  EXPECT_LT(worst, 1e-9);  // observed 4.2e-12
}

// The controller's order: forward_kinematics, then crba and nonlinear_effects, then the frames.
// The dynamics must leave the kinematics' results alone, and a new q must be placed anew.
TEST_P(Algorithms, FrameResultsSurviveDynamicsAndNewConfigurationsArePlaced) {
  const RobotModel m = model();
  RobotData data(m), fresh(m);
  RandomState rs(18);
  for (int sample = 0; sample < 10; ++sample) {
    const VectorXd q = rs.q(m), v = rs.vec(m.nv()), q2 = rs.q(m), v2 = rs.vec(m.nv());
    forward_kinematics(m, fresh, q, v);
    forward_kinematics(m, data, q, v);
    crba(m, data, q);
    nonlinear_effects(m, data, q, v2);
    rnea(m, data, q, v2, rs.vec(m.nv()));
    for (int frame : frames(m)) {
      EXPECT_EQ(frame_pose(m, data, frame).matrix(), frame_pose(m, fresh, frame).matrix());
      EXPECT_EQ(frame_velocity(m, data, frame), frame_velocity(m, fresh, frame));
      EXPECT_EQ(frame_acceleration_bias(m, data, frame), frame_acceleration_bias(m, fresh, frame));
    }
    RobotData other(m);
    crba(m, data, q2);
    crba(m, other, q2);
    EXPECT_EQ(data.M, other.M);
    nonlinear_effects(m, data, q, v);
    nonlinear_effects(m, other, q, v);
    EXPECT_EQ(data.h, other.h);
  }
}

INSTANTIATE_TEST_SUITE_P(TestTrees, Algorithms, ::testing::Values("chain", "tree"));

// Holding a joint folds its child links into the parent body (inertias added exactly); the same
// tree with that joint active at the same value and zero velocity must give the same M and h.
TEST(ReducedTree, HeldJointEqualsActiveJointAtRest) {
  std::vector<std::string> active = test::tree_active_joints();
  active.push_back("l_finger_a_joint");
  active.push_back("head_tilt");
  std::map<std::string, double> held = test::tree_held();
  const double q_finger = held.at("l_finger_a_joint"), q_head = held.at("head_tilt");
  held.erase("l_finger_a_joint");
  held.erase("head_tilt");
  const RobotModel full = RobotModel::from_urdf(test::urdf_file("tree.urdf"), active, held);
  const RobotModel reduced = test::tree_model();
  const int n = reduced.nv();
  ASSERT_EQ(full.nv(), n + 2);
  RobotData data_full(full), data_red(reduced);
  RandomState rs(21);
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rs.q(reduced), v = rs.vec(n);
    VectorXd q_full(n + 2), v_full = VectorXd::Zero(n + 2);
    q_full << q, q_finger, q_head;
    v_full.head(n) = v;
    crba(full, data_full, q_full);
    crba(reduced, data_red, q);
    nonlinear_effects(full, data_full, q_full, v_full);
    nonlinear_effects(reduced, data_red, q, v);
    EXPECT_LT((data_full.M.topLeftCorner(n, n) - data_red.M).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((data_full.h.head(n) - data_red.h).cwiseAbs().maxCoeff(), 1e-11);
    forward_kinematics(full, data_full, q_full, v_full);
    forward_kinematics(reduced, data_red, q, v);
    for (const char* frame : {"l_finger_a", "l_finger_b", "head", "r_ee", "l_ee"}) {
      const Isometry3d& X_full = frame_pose(full, data_full, full.frame_id(frame));
      const Isometry3d& X_red = frame_pose(reduced, data_red, reduced.frame_id(frame));
      EXPECT_LT((X_full.matrix() - X_red.matrix()).cwiseAbs().maxCoeff(), 1e-14) << frame;
    }
  }
}

// The URDF's fixed chain base → pedestal (offset, yawed) carries the first active joint.
TEST(ReducedTree, LinksBeforeFirstActiveJointAreFixedToWorld) {
  const RobotModel m = test::tree_model();
  RobotData data(m);
  const VectorXd q = VectorXd::Constant(m.nv(), 0.3);
  forward_kinematics(m, data, q, VectorXd::Ones(m.nv()));
  const Isometry3d& X_WP = frame_pose(m, data, m.frame_id("pedestal"));
  EXPECT_NEAR(X_WP.translation().x(), 0.05, 1e-15);
  EXPECT_NEAR(X_WP.translation().z(), 0.3, 1e-15);
  EXPECT_NEAR(Eigen::AngleAxisd(X_WP.linear()).angle(), 0.2, 1e-15);
  EXPECT_EQ(frame_velocity(m, data, m.frame_id("pedestal")).norm(), 0.0);
  Matrix6Xd J = Matrix6Xd::Constant(6, m.nv(), 1.0);
  frame_jacobian(m, data, m.frame_id("base"), J);
  EXPECT_EQ(J.norm(), 0.0);
}

// the links before the first active joint are the root's inertia: tree.urdf's pedestal, 10 kg with
// its centre 0.2 m up its own z axis
TEST(ReducedTree, TheRootsInertiaIsTheLinksFixedToWorld) {
  const RobotModel m = test::tree_model();
  RobotData data(m);
  forward_kinematics(m, data, VectorXd::Zero(m.nv()), VectorXd::Zero(m.nv()));
  const Isometry3d& X_WP = frame_pose(m, data, m.frame_id("pedestal"));
  EXPECT_DOUBLE_EQ(m.root().mass, 10.0);
  EXPECT_LT((m.root().c_B - X_WP * Vector3d(0.0, 0.0, 0.2)).norm(), 1e-15);
}

TEST(ReducedTree, LimitsComeFromTheUrdf) {
  const RobotModel m = test::tree_model();
  // joints in the order given: torso_yaw, l_shoulder, r_shoulder, r_elbow (continuous), l_slide, l_wrist
  EXPECT_EQ(m.q_low()[0], -1.5);
  EXPECT_EQ(m.q_high()[4], 0.15);
  EXPECT_EQ(m.q_low()[3], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.q_high()[3], std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.tau_max()[3], 30.0);
  EXPECT_EQ(m.qd_max()[5], 4.0);
  EXPECT_EQ(m.joint_names()[2], "r_shoulder");
}

// A chain with hand-computable numbers: link1 spins about z; at q = 0 the tip is at
// (0.25 + 0.2, 0, 0.1 + 0.3) and the gravity torque of j2 is g (1.5·0.12 + 1.0·(0.25 + 0.1)).
TEST(ReducedTree, ChainMatchesHandComputation) {
  const RobotModel m = test::chain_model();
  RobotData data(m);
  const VectorXd zero = VectorXd::Zero(3);
  forward_kinematics(m, data, zero, zero);
  const Isometry3d& X_WT = frame_pose(m, data, m.frame_id("tip"));
  EXPECT_LT((X_WT.translation() - Vector3d(0.45, 0.0, 0.4)).norm(), 1e-15);
  nonlinear_effects(m, data, zero, zero);
  EXPECT_NEAR(data.h[1], -9.81 * (1.5 * 0.12 + 1.0 * 0.35), 1e-12);  // y-axis: gravity pulls the arm down
  EXPECT_NEAR(data.h[0], 0.0, 1e-14);
  // M_33 = I_yy + m d² of link3 about j3
  crba(m, data, zero);
  EXPECT_NEAR(data.M(2, 2), 0.006 + 1.0 * 0.1 * 0.1, 1e-15);
}

}  // namespace
}  // namespace duet
