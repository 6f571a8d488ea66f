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

  bool any() const {
    return noise_position.any() || noise_velocity.any() || latency > 0 || drop_rate > 0.0 || !nonfinite.empty() ||
           !weak.empty() || !pushes.empty() || !skips.empty();
  }
  void emit(YAML::Emitter& out) const;  // the resolved `faults:` map
};

// Reads the `faults:` map at `node` (path "faults") of a run of `duration` s. Throws InputError
// naming file:line:column and key.
FaultSpec read_faults(const YamlReader& r, const YAML::Node& node, const std::vector<std::string>& qp_joints,
                      double duration);

}  // namespace duet::app
