#pragma once
// A scenario's `faults:` section (docs/faults.md): what the sensors, the actuators and the world do
// wrong during a run, as plain data and its reader. The fault models that act on the run are in
// app/runtime/faults.hpp.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "duet/sim/scene_data.hpp"
#include "duet/types.hpp"
#include "yaml_reader.hpp"

namespace duet::app {

// σ of the joint-sensor noise per joint class: torso_*, *_wrist_*, the other arm joints
struct NoiseByClass {
  double torso = 0.0, arm = 0.0, wrist = 0.0;
  bool any() const { return torso > 0.0 || arm > 0.0 || wrist > 0.0; }
};

// faults.model_error: the plant's model is not the controller's (the controller keeps the URDF's).
// Link masses and inertias scaled per class of the joint that moves them (torso_*, the other arm
// joints, *_wrist_* and the hand below it; the base, wheels and their links keep theirs), a payload
// mass in each hand (a point mass at the hand body's centre of mass), the QP joints' friction loss
// and damping scaled.
struct ModelError {
  double mass_torso = 1.0, mass_arm = 1.0, mass_wrist = 1.0;
  double payload_right = 0.0, payload_left = 0.0;  // kg
  double friction_scale = 1.0, damping_scale = 1.0;
  bool any() const {
    return mass_torso != 1.0 || mass_arm != 1.0 || mass_wrist != 1.0 || payload_right != 0.0 || payload_left != 0.0 ||
           friction_scale != 1.0 || damping_scale != 1.0;
  }
};

struct NonFiniteBurst {
  double start = 0.0;  // s
  int cycles = 1;
  double value = 0.0;  // NaN, +inf or −inf: every joint reading of those cycles
};

struct WeakActuator {
  std::vector<std::string> joints;  // QP joint names; empty = every QP joint
  double scale = 1.0;               // the actuator delivers scale × its T-N curve
};

struct Push {
  sim::Hand hand = sim::Hand::right;
  Vector3d force = Vector3d::Zero();  // N, in the world frame, at the hand frame's origin
  double start = 0.0, duration = 0.0;  // s
};

struct SkippedCycles {
  double start = 0.0;  // s
  int cycles = 1;
};

struct FaultSpec {
  NoiseByClass noise_position;  // rad
  NoiseByClass noise_velocity;  // rad/s
  int latency = 0;              // whole control cycles
  double drop_rate = 0.0;       // probability that a cycle's sensor packet is lost
  std::vector<NonFiniteBurst> nonfinite;
  std::vector<WeakActuator> weak;
  std::vector<Push> pushes;
  std::vector<SkippedCycles> skips;
  ModelError model_error;

  bool any() const {
    return noise_position.any() || noise_velocity.any() || latency > 0 || drop_rate > 0.0 || !nonfinite.empty() ||
           !weak.empty() || !pushes.empty() || !skips.empty() || model_error.any();
  }
  void emit(YAML::Emitter& out) const;  // the resolved `faults:` map
};

// Reads the `faults:` map at `node` (path "faults") of a run of `duration` s. Throws InputError
// naming file:line:column and key.
FaultSpec read_faults(const YamlReader& r, const YAML::Node& node, const std::vector<std::string>& qp_joints,
                      double duration);

}  // namespace duet::app
