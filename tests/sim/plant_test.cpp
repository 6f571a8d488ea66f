// sim's MuJoCo plant: loading errors, the T-N curve on every command, divergence reporting, state
// readings, no allocation per step. The standing tests are in standing_test.cpp.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "duet/error.hpp"
#include "duet/sim/mujoco_errors.hpp"
#include "duet/sim/plant.hpp"

// a counting global allocator, armed only inside the allocation test
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// the replaced operator new takes its memory from malloc, so free is the matching release (GCC's
// mismatched-new-delete check cannot see the replacement)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace duet::sim {
namespace {

namespace fs = std::filesystem;

const std::string kScene = DUET_SOURCE_DIR "/models/duet_scene.xml";

int actuator_index(const Plant& plant, const std::string& joint) {
  const auto& names = plant.actuated().names;
  return static_cast<int>(std::find(names.begin(), names.end(), joint) - names.begin());
}

TEST(PlantLoad, MissingFileNamesThePath) {
  try {
    Plant::load("/nonexistent/robot.xml");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.xml"), std::string::npos) << e.what();
  }
}

TEST(PlantLoad, ParseErrorIsPrefixedWithThePath) {
  const fs::path bad = fs::temp_directory_path() / "duet_plant_bad_model.xml";
  std::ofstream(bad) << "<mujoco>\n  <worldbody>\n    <geom type=\"sphere\" size=\"x\"/>\n  </worldbody>\n</mujoco>\n";
  try {
    Plant::load(bad.string());
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(bad.string(), 0), 0u) << what;  // starts with the path
    EXPECT_NE(what.find("line"), std::string::npos) << what;  // and keeps MuJoCo's line number
  }
  fs::remove(bad);
}

TEST(PlantLoad, ModelWithoutTorqueSpeedDataIsRejected) {
  const fs::path p = fs::temp_directory_path() / "duet_plant_no_user.xml";
  std::ofstream(p) << R"(<mujoco><worldbody><body name="base_link"><freejoint/><geom size="0.1"/>
    <body><joint name="j" type="hinge"/><geom size="0.05" pos="0 0 0.2"/></body></body></worldbody>
    <actuator><motor joint="j" ctrlrange="-1 1" ctrllimited="true"/></actuator></mujoco>)";
  EXPECT_THROW(Plant::load(p.string()), InputError);
  fs::remove(p);
}

TEST(PlantLoad, StartsAtHomeWithTheCurvesOfTheScene) {
  const Plant plant = Plant::load(kScene);
  const mjModel& m = plant.model();
  EXPECT_EQ(plant.actuated().size(), m.nu);
  const int i = actuator_index(plant, "r_shoulder_pitch");
  EXPECT_DOUBLE_EQ(plant.curve(i).tau_max, 100.0);
  EXPECT_DOUBLE_EQ(plant.curve(i).qd_max, 3.0);
  EXPECT_DOUBLE_EQ(plant.curve(i).c, 0.5);
  const int key = mj_name2id(&m, mjOBJ_KEY, "home");
  ASSERT_GE(key, 0);
  for (int k = 0; k < m.nq; ++k) EXPECT_EQ(plant.data().qpos[k], m.key_qpos[key * m.nq + k]);
}

// SPEC §1: the plant passes every command through the T-N curve at the measured q̇
TEST(PlantTorques, AppliedTorqueFollowsTheTorqueSpeedCurve) {
  Plant plant = Plant::load(kScene);
  const JointSet elbow = plant.joints({"r_elbow_pitch"});
  const int i = actuator_index(plant, "r_elbow_pitch");
  const TorqueSpeedCurve& curve = plant.curve(i);
  const double q = plant.data().qpos[elbow.qpos_adr[0]];
  struct Case {
    double qd_fraction, command, expected_fraction;
  };
  // speeds as fractions of q̇_max, torques as fractions of τ_max
  for (const Case& c : {Case{0.0, 0.3, 0.3}, Case{0.0, 5.0, 1.0}, Case{0.0, -5.0, -1.0}, Case{0.5, 5.0, 1.0},
                        Case{0.75, 5.0, 0.5}, Case{0.75, -5.0, -1.0}, Case{-0.75, -5.0, -0.5},
                        Case{1.2, 5.0, 0.0}, Case{1.2, -0.2, -0.2}}) {
    SCOPED_TRACE(testing::Message() << "qd " << c.qd_fraction << " cmd " << c.command);
    VectorXd qv(1), qdv(1), tau(1);
    qv << q;
    qdv << c.qd_fraction * curve.qd_max;
    plant.set_joint_state(elbow, qv, qdv);
    tau << c.command * curve.tau_max;
    plant.set_torques(elbow, tau);
    ASSERT_TRUE(plant.step(1).ok());
    EXPECT_NEAR(plant.applied_torques()[i], c.expected_fraction * curve.tau_max, 1e-12);
    // what MuJoCo actually applied to the joint during that step
    EXPECT_NEAR(plant.data().actuator_force[i], c.expected_fraction * curve.tau_max, 1e-12);
  }
}

TEST(PlantTorques, CommandsByNameReachTheirOwnMotors) {
  Plant plant = Plant::load(kScene);
  const JointSet set = plant.joints({"l_wrist_roll", "torso_yaw", "head_tilt"});
  VectorXd tau(3);
  tau << 1.0, -2.0, 3.0;
  plant.set_torques(set, tau);
  EXPECT_EQ(plant.commanded_torques()[actuator_index(plant, "l_wrist_roll")], 1.0);
  EXPECT_EQ(plant.commanded_torques()[actuator_index(plant, "torso_yaw")], -2.0);
  EXPECT_EQ(plant.commanded_torques()[actuator_index(plant, "head_tilt")], 3.0);
  EXPECT_EQ(plant.commanded_torques().cwiseAbs().sum(), 6.0);
  EXPECT_THROW(plant.set_torques(set, VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(plant.set_torques(VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(plant.joints({"no_such_joint"}), InputError);
  EXPECT_THROW(plant.joints({"base"}), InputError);  // the free joint is not 1-DoF
  EXPECT_EQ(plant.joints({"l_gripper_mimic"}).actuator[0], -1);
}

// SPEC §7: MuJoCo resets the state silently on bad numbers; the plant reports it and stops
TEST(PlantDivergence, NanCommandIsReportedAndSteppingStops) {
  Plant plant = Plant::load(kScene);
  VectorXd tau = VectorXd::Zero(plant.actuated().size());
  tau[actuator_index(plant, "r_wrist_pitch")] = std::numeric_limits<double>::quiet_NaN();
  plant.set_torques(tau);
  const StepStatus s = plant.step(5);
  EXPECT_EQ(s.code, StepCode::diverged);
  EXPECT_EQ(s.warning, mjWARN_BADCTRL);
  EXPECT_EQ(s.substep, 0);
  EXPECT_NE(describe(s).find("mjWARN_BADCTRL"), std::string::npos);
  const double t = plant.time();
  EXPECT_EQ(plant.step(1).code, StepCode::diverged);  // refuses to go on
  EXPECT_EQ(plant.time(), t);
  plant.reset_home();
  EXPECT_TRUE(plant.step(1).ok());
}

TEST(PlantDivergence, RunawayVelocityIsReportedAsDivergence) {
  Plant plant = Plant::load(kScene);
  const JointSet j = plant.joints({"r_forearm_yaw"});
  VectorXd q(1), qd(1);
  plant.read_q(j, q);
  qd << 1e12;  // MuJoCo's bad-number threshold is 1e10
  plant.set_joint_state(j, q, qd);
  const StepStatus s = plant.step(3);
  EXPECT_EQ(s.code, StepCode::diverged);
  // MuJoCo 2.2.2 catches it as a bad velocity or as the bad acceleration it causes
  EXPECT_TRUE(s.warning == mjWARN_BADQVEL || s.warning == mjWARN_BADQACC) << describe(s);
}

TEST(PlantState, ReadingsDescribeTheStateAfterTheStep) {
  Plant plant = Plant::load(kScene);
  ASSERT_TRUE(plant.step(50).ok());  // zero torques: the arms start to fall
  // recompute everything from the current qpos/qvel on a copy
  const mjModel* m = &plant.model();
  DataPtr copy(mj_makeData(m));
  mj_copyData(copy.get(), m, &plant.data());
  mj_forward(m, copy.get());
  for (Hand h : {Hand::right, Hand::left}) {
    const int s = plant.site_id(h);
    const Isometry3d X = plant.hand_pose_world(h);
    EXPECT_LT((X.translation() - Eigen::Map<const Vector3d>(copy->site_xpos + 3 * s)).norm(), 1e-12);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R = X.linear();
    EXPECT_LT((Eigen::Map<const Eigen::Matrix<double, 9, 1>>(R.data()) -
               Eigen::Map<const Eigen::Matrix<double, 9, 1>>(copy->site_xmat + 9 * s)).norm(), 1e-12);
  }
  // the framepos sensor agrees too
  const int sensor = mj_name2id(m, mjOBJ_SENSOR, "r_ee_pos");
  ASSERT_GE(sensor, 0);
  EXPECT_LT((plant.hand_pose_world(Hand::right).translation() -
             Eigen::Map<const Vector3d>(plant.data().sensordata + m->sensor_adr[sensor])).norm(), 1e-12);
  // joint readings are qpos / qvel
  const JointSet j = plant.joints({"r_elbow_pitch", "l_shoulder_roll"});
  VectorXd q(2), qd(2);
  plant.read_q(j, q);
  plant.read_qd(j, qd);
  EXPECT_EQ(q[1], plant.data().qpos[j.qpos_adr[1]]);
  EXPECT_EQ(qd[0], plant.data().qvel[j.dof_adr[0]]);
  EXPECT_NE(qd[0], 0.0);
}

TEST(PlantStep, SubstepsOfASetTimestepSpanOneControlPeriod) {
  // 10 substeps of 0.1 ms are one 1 ms control period: MuJoCo's own clock says so, and a body in
  // free fall (the gripper's slide joint, whose axis is not horizontal, is enough) moves as it does
  // in one 1 ms step of the same plant to O(h) of the Euler step
  Plant fine = Plant::load(kScene);
  Plant coarse = Plant::load(kScene);
  EXPECT_EQ(fine.timestep(), 1e-3);  // the model file's
  fine.set_timestep(1e-4);
  EXPECT_EQ(fine.timestep(), 1e-4);
  const double t0 = fine.time();
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(fine.step(10).ok());
    ASSERT_TRUE(coarse.step(1).ok());
  }
  EXPECT_NEAR(fine.time() - t0, 0.1, 1e-12);
  EXPECT_NEAR(coarse.time() - t0, 0.1, 1e-12);
  // the arms fall under zero torque: after 0.1 s both plants have moved the same joints by about
  // the same amount (Euler at 1 ms against 0.1 ms: within 10 %)
  const JointSet j = fine.joints({"r_shoulder_pitch", "l_elbow_pitch"});
  VectorXd q_fine(2), q_coarse(2), q_home(2);
  Plant home = Plant::load(kScene);
  home.read_q(j, q_home);
  fine.read_q(j, q_fine);
  coarse.read_q(j, q_coarse);
  for (int i = 0; i < 2; ++i) {
    const double moved = q_coarse[i] - q_home[i];
    ASSERT_GT(std::abs(moved), 1e-3);
    EXPECT_NEAR(q_fine[i] - q_home[i], moved, 0.1 * std::abs(moved));
  }
}

TEST(PlantStep, TimestepOutsideItsRangeIsRefused) {
  Plant plant = Plant::load(kScene);
  for (const double h : {0.0, -1e-3, 0.2, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(plant.set_timestep(h), InputError) << h;
  EXPECT_EQ(plant.timestep(), 1e-3);
}

TEST(PlantState, HandPoseInTheBaseFrameIgnoresWhereTheBaseStands) {
  Plant plant = Plant::load(kScene);
  const Isometry3d X_BR0 = plant.hand_pose_base(Hand::right);
  const Isometry3d X_BL0 = plant.hand_pose_base(Hand::left);
  EXPECT_TRUE(plant.base_pose().isApprox(Isometry3d::Identity(), 1e-12));
  Isometry3d X_WB = Isometry3d::Identity();
  X_WB.rotate(Eigen::AngleAxisd(0.7, Vector3d::UnitZ()));
  X_WB.translation() << 1.5, -0.4, 0.0;
  plant.set_base_pose(X_WB);
  EXPECT_TRUE(plant.base_pose().isApprox(X_WB, 1e-12));
  EXPECT_TRUE(plant.hand_pose_base(Hand::right).isApprox(X_BR0, 1e-12));
  EXPECT_TRUE(plant.hand_pose_base(Hand::left).isApprox(X_BL0, 1e-12));
  EXPECT_TRUE(plant.hand_pose_world(Hand::right).isApprox(X_WB * X_BR0, 1e-12));
  EXPECT_LT(plant.base_velocity().norm(), 1e-15);
}

TEST(PlantStep, SteppingAllocatesNothing) {
  Plant plant = Plant::load(kScene);
  const JointSet arm = plant.joints({"r_shoulder_pitch", "r_elbow_pitch"});
  VectorXd tau(2), q(2), qd(2), all = VectorXd::Zero(plant.actuated().size());
  tau << 5.0, 2.0;
  ASSERT_TRUE(plant.step(2).ok());  // warm up
  g_allocations = 0;
  g_count_allocations = true;
  for (int i = 0; i < 20; ++i) {
    plant.set_torques(arm, tau);
    plant.set_torques(all);
    const StepStatus s = plant.step(2);
    plant.read_q(arm, q);
    plant.read_qd(arm, qd);
    const Isometry3d X = plant.hand_pose_base(Hand::left);
    if (!s.ok() || !std::isfinite(X.translation().x())) break;
  }
  g_count_allocations = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace duet::sim
