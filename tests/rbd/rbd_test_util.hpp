#pragma once
// Shared helpers of the rigid-body tests: the test URDFs and seeded random states.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "duet/robot_model.hpp"

namespace duet::test {

inline std::string urdf_file(const std::string& name) { return std::string(DUET_TEST_DATA_DIR) + "/urdf/" + name; }

// the branched test tree with its four active joints of the right and left branches and the
// torso; head_tilt and the two fingers are held
inline const std::vector<std::string>& tree_active_joints() {
  static const std::vector<std::string> joints{"torso_yaw", "l_shoulder", "r_shoulder", "r_elbow", "l_slide",
                                               "l_wrist"};
  return joints;
}
inline const std::map<std::string, double>& tree_held() {
  static const std::map<std::string, double> held{{"head_tilt", 0.3}, {"l_finger_a_joint", 0.4},
                                                  {"l_finger_b_joint", -0.4}};
  return held;
}
inline RobotModel tree_model() { return RobotModel::from_urdf(urdf_file("tree.urdf"), tree_active_joints(), tree_held()); }
inline RobotModel chain_model() { return RobotModel::from_urdf(urdf_file("chain3.urdf"), {"j1", "j2", "j3"}); }

// q uniform in the limits (±π where unlimited), v and a uniform in ±2
struct RandomState {
  explicit RandomState(unsigned seed) : rng(seed) {}
  VectorXd q(const RobotModel& model) {
    VectorXd x(model.nv());
    for (int i = 0; i < model.nv(); ++i) {
      const double lo = std::isfinite(model.q_low()[i]) ? model.q_low()[i] : -M_PI;
      const double hi = std::isfinite(model.q_high()[i]) ? model.q_high()[i] : M_PI;
      x[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    return x;
  }
  VectorXd vec(int n, double scale = 2.0) {
    VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = std::uniform_real_distribution<double>(-scale, scale)(rng);
    return x;
  }
  std::mt19937 rng;
};

}  // namespace duet::test
