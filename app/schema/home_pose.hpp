#pragma once
// The robot's joints as a scenario names them: the QP's joints in order and the home posture file
// (models/home_pose.yaml). Plain data: the model and the plant are built from them in
// app/runtime/robot_setup.hpp.

#include <map>
#include <string>
#include <vector>

namespace duet::app {

// [torso 3, right arm 8, left arm 8]: the QP's variables, in order.
const std::vector<std::string>& qp_joint_names();

// Reads a home-pose file (YAML map joint name -> value). Throws InputError with file:line and key.
std::map<std::string, double> read_home_pose(const std::string& path);

}  // namespace duet::app
