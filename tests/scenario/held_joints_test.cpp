// The joints outside the QP (head, right hand's fingers, left gripper) are held at home by an
// inverse-dynamics servo on MuJoCo's mass matrix: τ_o = [M a]_o + bias_o with the QP joints at the
// stabilizer's commanded acceleration (docs/robot.md). Checked against MuJoCo's own inverse dynamics
// (mj_inverse, an RNE pass on qacc rather than the product with qM) at a state off home.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <random>
#include <string>

#include "expect.hpp"
#include "robot_setup.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

TEST(HeldJoints, TheServoIsMuJoCosInverseDynamicsOfTheCommandedAccelerations) {
  const Scenario s = load_scenario(DUET_SOURCE_DIR "/scenarios/e1_tracking_constrained.yaml", {});
  RobotSetup robot = RobotSetup::load(s.urdf, s.mjcf, s.home);
  const int n_qp = robot.qp_set.size(), n_o = robot.other_set.size();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto noise = [&](int n, double scale) {
    VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = scale * u(rng);
    return v;
  };
  // off home and moving: the held joints 0.05 rad out, 0.5 rad/s; the QP joints 0.1 rad out, 1 rad/s
  const VectorXd q_o = robot.q_home_other + noise(n_o, 0.05), qd_o = noise(n_o, 0.5);
  robot.plant.set_joint_state(robot.other_set, q_o, qd_o);
  robot.plant.set_joint_state(robot.qp_set, robot.q_home_qp + noise(n_qp, 0.1), noise(n_qp, 1.0));
  robot.plant.forward();
  const VectorXd qdd_qp = noise(n_qp, 5.0);
  robot.hold_other_joints(qdd_qp);

  // MuJoCo's inverse dynamics without constraints and passive forces: qfrc_inverse = M qacc + bias
  const mjModel& m0 = robot.plant.model();
  mjModel* m = mj_copyModel(nullptr, &m0);
  m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_PASSIVE;
  mjData* d = mj_makeData(m);
  mju_copy(d->qpos, robot.plant.data().qpos, m->nq);
  mju_copy(d->qvel, robot.plant.data().qvel, m->nv);
  mju_zero(d->qacc, m->nv);  // the base at rest, as the stabilizer's model has it
  for (int k = 0; k < n_qp; ++k) d->qacc[robot.qp_set.dof_adr[static_cast<std::size_t>(k)]] = qdd_qp[k];
  const double omega = 30.0;  // the servo's ω (app/runtime/robot_setup.cpp)
  const int mimic = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "l_gripper_mimic")];
  int gripper = -1;
  for (int i = 0; i < n_o; ++i) {
    const std::string& name = robot.other_set.names[static_cast<std::size_t>(i)];
    if (name.rfind("wheel", 0) == 0) continue;
    const int dof = robot.other_set.dof_adr[static_cast<std::size_t>(i)];
    d->qacc[dof] = omega * omega * (robot.q_home_other[i] - q_o[i]) - 2.0 * omega * qd_o[i];
    if (name == "l_gripper") gripper = i, d->qacc[mimic] = d->qacc[dof];
  }
  ASSERT_GE(gripper, 0);
  mj_inverse(m, d);

  const VectorXd& tau = robot.plant.commanded_torques();
  int checked = 0;
  for (int i = 0; i < n_o; ++i) {
    const std::string& name = robot.other_set.names[static_cast<std::size_t>(i)];
    if (name.rfind("wheel", 0) == 0) continue;
    const int dof = robot.other_set.dof_adr[static_cast<std::size_t>(i)];
    const double expected = d->qfrc_inverse[dof] + (i == gripper ? d->qfrc_inverse[mimic] : 0.0);
    const int actuator = robot.other_set.actuator[static_cast<std::size_t>(i)];
    EXPECT_NEAR(tau[actuator], expected, 1e-9 * (1.0 + std::abs(expected))) << name;
    ++checked;
  }
  EXPECT_GE(checked, 10);  // the head, the fingers, the gripper
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace
}  // namespace duet::app
