#pragma once
// The robot as a run sees it: core's model of the QP's 19 joints (torso, right arm, left arm, SPEC
// §2), the MuJoCo plant, the home posture, and the servo that holds every joint outside the QP
// (wheels, head, hand, gripper).

#include <map>
#include <string>
#include <vector>

#include "duet/robot_model.hpp"
#include "duet/sim/plant.hpp"
#include "home_pose.hpp"

namespace duet::app {

struct RobotSetup {
  std::map<std::string, double> home;
  std::vector<std::string> qp_joints;
  RobotModel model;  // core, the 19 QP joints active, the others held at home
  sim::Plant plant;  // MuJoCo, at home, at rest
  sim::JointSet qp_set, other_set;
  VectorXd q_home_qp, q_home_other;
  VectorXd kp_other, kd_other;  // the other joints' loop: ω², 2ω (wheels: N·m/rad, N·m·s/rad)

  // Paths are resolved with data_path(). Throws InputError for a missing or bad file.
  static RobotSetup load(const std::string& urdf, const std::string& mjcf, const std::string& home_file);

  // The joints outside the QP held at home by an inverse-dynamics servo on MuJoCo's own mass matrix:
  // τ_o = [M a]_o + bias_o, with a_o = kp (q_home − q) − kd q̇ for the held joints, a_qp = qdd_qp (the
  // stabilizer's commanded acceleration of the QP joints: the hand's fingers follow the wrist instead
  // of being flung by it) and 0 for the base; the gripper also carries its mimic finger's row. The
  // wheels hold the base by a velocity loop, τ = kp (q_home − q) − kd q̇ + bias.
  void hold_other_joints(const Eigen::Ref<const VectorXd>& qdd_qp);

 private:
  RobotSetup(RobotModel m, sim::Plant p) : model(std::move(m)), plant(std::move(p)) {}
  VectorXd q_other_, qd_other_, tau_other_;
  VectorXd a_full_, Ma_full_;     // MuJoCo's nv: the acceleration of every dof, M times it
  std::vector<bool> wheel_;       // per other joint: a wheel (velocity loop, not the servo)
  std::vector<int> coupled_dof_;  // per other joint: the dof of its mimic twin, -1 if none
};

}  // namespace duet::app
