// The robot stands (the acceptance tests of the robot brief, SPEC §1): held at home, and with the arms
// and torso swinging, the free base neither creeps nor tips and MuJoCo raises no warning.
//
// The hold law has the structure of the paper's torque stabilizer (Fig. 3(c)), with MuJoCo's own M and
// h (qfrc_bias) as the compensation:
//
//   τ = M(q)·(ω²(q_des − q) + 2ω(q̇_des − q̇)) + h(q, q̇)     over the actuated joints (base acceleration 0)
//
// the mimic finger's row folded into its driver (q_b = c0 + c1 q_a ⇒ τ_a += c1 τ_b); the wheels by a
// velocity loop τ = h − k_w q̇. A diagonal PD (τ = M_ii(ω² e + 2ω ė) + h) is NOT enough at ω = 30 rad/s:
// the torso and right arm couple, the explicit loop excites the base on its soft contacts and the
// robot hops (observed while writing this test).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "duet/sim/mujoco_errors.hpp"
#include "duet/sim/plant.hpp"

namespace duet::sim {
namespace {

const std::string kScene = DUET_SOURCE_DIR "/models/duet_scene.xml";

class HoldController {
 public:
  HoldController(const Plant& plant, double omega, double wheel_gain)
      : omega_(omega), wheel_gain_(wheel_gain), a_(static_cast<size_t>(plant.model().nv), 0.0),
        Ma_(static_cast<size_t>(plant.model().nv), 0.0) {
    const mjModel& m = plant.model();
    const JointSet& joints = plant.actuated();
    mimic_dof_.assign(static_cast<size_t>(joints.size()), -1);
    mimic_gain_.assign(static_cast<size_t>(joints.size()), 0.0);
    wheel_.assign(static_cast<size_t>(joints.size()), false);
    for (int i = 0; i < joints.size(); ++i) {
      const size_t k = static_cast<size_t>(i);
      wheel_[k] = joints.names[k].rfind("wheel_", 0) == 0;
      for (int e = 0; e < m.neq; ++e) {
        if (m.eq_type[e] == mjEQ_JOINT && m.jnt_dofadr[m.eq_obj2id[e]] == joints.dof_adr[k]) {
          mimic_dof_[k] = m.jnt_dofadr[m.eq_obj1id[e]];
          mimic_gain_[k] = m.eq_data[mjNEQDATA * e + 1];
        }
      }
    }
  }

  void compute(const Plant& plant, const VectorXd& q_des, const VectorXd& qd_des, VectorXd& tau) {
    const mjModel& m = plant.model();
    const mjData& d = plant.data();
    const JointSet& joints = plant.actuated();
    std::fill(a_.begin(), a_.end(), 0.0);
    // desired accelerations ω² e + 2ω ė (the mimic finger follows its driver)
    for (int i = 0; i < joints.size(); ++i) {
      const size_t k = static_cast<size_t>(i);
      if (wheel_[k]) continue;
      const double e = q_des[i] - d.qpos[joints.qpos_adr[k]];
      const double e_dot = qd_des[i] - d.qvel[joints.dof_adr[k]];
      const double acc = omega_ * omega_ * e + 2.0 * omega_ * e_dot;
      a_[static_cast<size_t>(joints.dof_adr[k])] = acc;
      if (mimic_dof_[k] >= 0) a_[static_cast<size_t>(mimic_dof_[k])] = mimic_gain_[k] * acc;
    }
    mj_mulM(&m, &d, Ma_.data(), a_.data());
    for (int i = 0; i < joints.size(); ++i) {
      const size_t k = static_cast<size_t>(i);
      const int dof = joints.dof_adr[k];
      double t = d.qfrc_bias[dof] + Ma_[static_cast<size_t>(dof)];
      if (mimic_dof_[k] >= 0) t += mimic_gain_[k] * (d.qfrc_bias[mimic_dof_[k]] + Ma_[static_cast<size_t>(mimic_dof_[k])]);
      if (wheel_[k]) t = d.qfrc_bias[dof] - wheel_gain_ * d.qvel[dof];  // velocity loop to zero speed
      tau[i] = t;
    }
  }

 private:
  double omega_;
  double wheel_gain_;
  std::vector<double> a_, Ma_;
  std::vector<int> mimic_dof_;
  std::vector<double> mimic_gain_;
  std::vector<bool> wheel_;
};

// a wheel drives the whole robot through its contact: its effective inertia is ≈ (m_robot/2)·r² (≈ 0.5
// kg·m²), not its own 0.01 kg·m²; k_w = 10 N·m·s/rad gives the base a 0.1 s time constant and keeps the
// explicit loop stable when a wheel is unloaded (k_w·Δt/I_wheel = 1 < 2)
constexpr double kWheelGain = 10.0;

struct Motion {
  double base_xy = 0.0;     // largest planar displacement of the base origin [m]
  double base_z = 0.0;      // largest vertical displacement [m]
  double tilt = 0.0;        // largest tilt of the base z axis [rad]
  double yaw = 0.0;         // largest heading change [rad]
  double joint = 0.0;       // largest |q − q_des| over the actuated joints
  std::string worst_joint;
};

// Runs `seconds` of the hold law towards q_des(t) = q_home + A sin(2π f t); every step must be ok.
Motion run(Plant& plant, const VectorXd& amplitude, double f, double seconds, double omega) {
  const JointSet& joints = plant.actuated();
  const int n = joints.size();
  VectorXd q_home(n), q_des(n), qd_des(n), q(n), tau(n);
  plant.read_q(joints, q_home);
  HoldController hold(plant, omega, kWheelGain);
  const Isometry3d X_WB0 = plant.base_pose();
  const double w = 2.0 * M_PI * f;
  Motion out;
  const int steps = static_cast<int>(std::lround(seconds / plant.timestep()));
  for (int s = 0; s < steps; ++s) {
    const double t = plant.time();
    q_des = q_home + amplitude * std::sin(w * t);
    qd_des = amplitude * (w * std::cos(w * t));
    hold.compute(plant, q_des, qd_des, tau);
    plant.set_torques(tau);
    const StepStatus status = plant.step(1);
    EXPECT_TRUE(status.ok()) << describe(status);
    if (!status.ok()) break;
    const Isometry3d X_WB = plant.base_pose();
    const Vector3d dp = X_WB.translation() - X_WB0.translation();
    out.base_xy = std::max(out.base_xy, dp.head<2>().norm());
    out.base_z = std::max(out.base_z, std::abs(dp.z()));
    out.tilt = std::max(out.tilt, std::acos(std::clamp(X_WB.linear()(2, 2), -1.0, 1.0)));
    out.yaw = std::max(out.yaw, std::abs(std::atan2(X_WB.linear()(1, 0), X_WB.linear()(0, 0))));
    plant.read_q(joints, q);
    // wheels have no position target: their drift shows up in the base displacement
    for (int i = 0; i < n; ++i) {
      if (joints.names[static_cast<size_t>(i)].rfind("wheel_", 0) == 0) continue;
      const double e = std::abs(q[i] - q_des[i]);
      if (e > out.joint) out.joint = e, out.worst_joint = joints.names[static_cast<size_t>(i)];
    }
  }
  return out;
}

TEST(PlantStanding, RobotStandsAtHomeUnderGravityCompensatedPd) {
  Plant plant = Plant::load(kScene);
  take_mujoco_warnings();
  const Motion m = run(plant, VectorXd::Zero(plant.actuated().size()), 0.0, 10.0, 30.0);
  std::printf("standing 10 s: base %.3g m planar, %.3g m vertical, tilt %.3g rad; worst joint %.3g rad (%s)\n",
              m.base_xy, m.base_z, m.tilt, m.joint, m.worst_joint.c_str());
  EXPECT_LT(std::hypot(m.base_xy, m.base_z), 1e-3);
  EXPECT_LT(m.joint, 1e-3) << m.worst_joint;
  EXPECT_LT(plant.base_velocity().norm(), 1e-4);
  // the wheels held by their velocity loop have not turned either
  const JointSet wheels = plant.joints({"wheel_left", "wheel_right"});
  VectorXd q_wheels(2);
  plant.read_q(wheels, q_wheels);
  EXPECT_LT(q_wheels.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_TRUE(take_mujoco_warnings().empty());
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(plant.data().warning[w].number, 0) << "warning " << w;
}

// SPEC §1: must not tip or creep while the arms move. Shoulder pitch and elbow of both arms ±0.4 rad,
// torso yaw ±0.2 rad, at 0.5 Hz (far faster than the 0.01 Hz of Table I), for 6 s.
TEST(PlantStanding, BaseNeitherTipsNorCreepsWhileTheArmsSwing) {
  Plant plant = Plant::load(kScene);
  const JointSet& joints = plant.actuated();
  VectorXd amplitude = VectorXd::Zero(joints.size());
  for (int i = 0; i < joints.size(); ++i) {
    const std::string& name = joints.names[static_cast<size_t>(i)];
    if (name == "r_shoulder_pitch" || name == "l_shoulder_pitch" || name == "r_elbow_pitch" || name == "l_elbow_pitch")
      amplitude[i] = 0.4;
    if (name == "torso_yaw") amplitude[i] = 0.2;
  }
  const Motion m = run(plant, amplitude, 0.5, 6.0, 30.0);
  std::printf("arms swinging 6 s: base %.3g m planar, %.3g m vertical, tilt %.3g rad, yaw %.3g rad; "
              "tracking %.3g rad (%s)\n", m.base_xy, m.base_z, m.tilt, m.yaw, m.joint, m.worst_joint.c_str());
  EXPECT_LT(m.base_xy, 5e-3);
  EXPECT_LT(m.base_z, 1e-3);
  EXPECT_LT(m.tilt, 0.02);
  EXPECT_LT(m.yaw, 0.02);
}

}  // namespace
}  // namespace duet::sim
