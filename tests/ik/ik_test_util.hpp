#pragma once
// Shared set-up of the IK tests: the duet robot reduced to the QP's 19 joints (torso, right arm,
// left arm), the other joints held at the home pose of models/home_pose.yaml, and seeded random
// states inside the joint limits.

#include <yaml-cpp/yaml.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "duet/collision.hpp"
#include "duet/robot_model.hpp"

namespace duet::test {

// a file of the source tree's models/ (the IK's tests link core alone, not the program's data_path)
inline std::string model_file(const std::string& name) { return std::string(DUET_SOURCE_DIR) + "/models/" + name; }

inline const std::vector<std::string>& qp_joints() {
  static const std::vector<std::string> names = {
      "torso_yaw",        "torso_pitch",     "torso_roll",       "r_shoulder_yaw",  "r_shoulder_pitch",
      "r_shoulder_roll",  "r_upper_arm_yaw", "r_elbow_pitch",    "r_forearm_yaw",   "r_wrist_pitch",
      "r_wrist_roll",     "l_shoulder_yaw",  "l_shoulder_pitch", "l_shoulder_roll", "l_upper_arm_yaw",
      "l_elbow_pitch",    "l_forearm_yaw",   "l_wrist_pitch",    "l_wrist_roll"};
  return names;
}

inline std::map<std::string, double> home_pose() {
  std::map<std::string, double> pose;
  const YAML::Node root = YAML::LoadFile(model_file("home_pose.yaml"));
  for (const auto& kv : root) pose[kv.first.as<std::string>()] = kv.second.as<double>();
  return pose;
}

// the joints outside the QP, held at the home pose
inline std::map<std::string, double> held_joints() {
  auto held = home_pose();
  for (const auto& name : qp_joints()) held.erase(name);
  return held;
}

inline const RobotModel& duet_model() {
  static const RobotModel model =
      RobotModel::from_urdf(model_file("duet.urdf"), qp_joints(), held_joints());
  return model;
}

inline VectorXd home_q() {
  const auto pose = home_pose();
  VectorXd q(static_cast<Eigen::Index>(qp_joints().size()));
  for (size_t i = 0; i < qp_joints().size(); ++i) q[static_cast<Eigen::Index>(i)] = pose.at(qp_joints()[i]);
  return q;
}

// models/self_collision.yaml as core's spec (the program reads it through the schema)
inline collision::CollisionSpec self_collision_spec() {
  const YAML::Node root = YAML::LoadFile(model_file("self_collision.yaml"));
  collision::CollisionSpec spec;
  spec.links = root["links"].as<std::vector<std::string>>();
  spec.min_chain_distance = root["min_chain_distance"].as<int>();
  for (const auto& p : root["exclude"]) spec.exclude.emplace_back(p[0].as<std::string>(), p[1].as<std::string>());
  return spec;
}

inline const collision::CollisionModel& duet_collision_model() {
  static const collision::CollisionModel cm = collision::CollisionModel::from_urdf(duet_model(), self_collision_spec());
  return cm;
}

class Random {
 public:
  explicit Random(unsigned seed) : gen_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen_); }
  // inside the joint limits, 10% away from them
  VectorXd q(const RobotModel& m) {
    VectorXd q(m.nv());
    for (int i = 0; i < m.nv(); ++i) {
      const double lo = m.q_low()[i], hi = m.q_high()[i], pad = 0.1 * (hi - lo);
      q[i] = uniform(lo + pad, hi - pad);
    }
    return q;
  }
  VectorXd vector(int n, double scale) {
    VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = uniform(-scale, scale);
    return v;
  }
  Vector3d vec3(double scale) { return Vector3d(uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale)); }

 private:
  std::mt19937 gen_;
};

}  // namespace duet::test
