#pragma once
// The robot as a run sees it: core's model of the QP's 19 joints (torso, right arm, left arm, SPEC
// §2), the MuJoCo plant, the home posture, and the PD loops that hold every joint outside the QP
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
  VectorXd kp_other, kd_other;  // PD of the other joints (critically damped on their own inertia)

  // Paths are resolved with data_path(). Throws InputError for a missing or bad file.
  static RobotSetup load(const std::string& urdf, const std::string& mjcf, const std::string& home_file);

  // τ = kp (q_home − q) − kd q̇ + bias on the joints outside the QP (wheels: their position at home;
  // the gripper also carries its mimic finger's bias).
  void hold_other_joints();

 private:
  RobotSetup(RobotModel m, sim::Plant p) : model(std::move(m)), plant(std::move(p)) {}
  VectorXd q_other_, qd_other_, tau_other_;
  std::vector<int> coupled_dof_;  // per other joint: the dof of its mimic twin, -1 if none
};

}  // namespace duet::app
