#pragma once
// Run-time faults (docs/faults.md): what the sensors, the actuators and the world do wrong during a
// run, set in a scenario's `faults:` section. The controller's reactions are in closed_loop.cpp:
//
//   joint sensors  true q, q̇ → + Gaussian noise → delay line (latency) → packet loss (hold last)
//                  → non-finite bursts → [controller] a non-finite reading is never used: the IK
//                  holds (damping, q̈_ref = −c q̇_ref) and the stabilizer uses the last finite reading
//   actuators      the stabilizer's τ → a weaker T-N curve on chosen joints → MuJoCo
//   world          external forces on a hand (push); skipped control cycles (the plant keeps the
//                  last torque)
//
// Everything is sized at construction: nothing here allocates inside the control cycle.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "duet/sim/plant.hpp"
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

// Bits of the log's `fault` column
enum FaultBit : unsigned {
  kFaultDropped = 1,     // the sensor packet of this cycle was lost (the last one is used)
  kFaultNonFinite = 2,   // the reading had a NaN / inf
  kFaultPush = 4,        // an external force acts on a hand
  kFaultSkipped = 8,     // the controller skipped this cycle
  kFaultWeakClamp = 16,  // the weak actuator cut the stabilizer's torque
};

// The joint-sensor path: noise, latency, packet loss and non-finite bursts, seeded.
class SensorChannel {
 public:
  SensorChannel(const FaultSpec& spec, const std::vector<std::string>& joints, std::uint64_t seed, double dt);

  // The reading the controller gets at cycle k from the true state; returns FaultBit flags.
  unsigned read(std::int64_t k, const VectorXd& q_true, const VectorXd& qd_true, VectorXd& q, VectorXd& qd);

 private:
  const FaultSpec& spec_;
  double dt_;
  VectorXd sigma_q_, sigma_qd_;
  std::vector<VectorXd> ring_q_, ring_qd_;  // latency + 1 slots
  VectorXd last_q_, last_qd_;
  bool have_last_ = false;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

// The weaker actuators: per-joint scale of the T-N curve (1 = healthy).
class ActuatorFaults {
 public:
  ActuatorFaults(const FaultSpec& spec, const std::vector<std::string>& joints, const VectorXd& tau_max,
                 const VectorXd& qd_max, double tn_knee);
  // Clamps τ to the weak curve at the true q̇; true when it cut something.
  bool apply(const VectorXd& qd_true, VectorXd& tau);

 private:
  bool active_ = false;
  VectorXd tau_max_, qd_max_, c_, low_, high_;
};

// External forces on the hands, through MuJoCo's xfrc_applied of the hand body (the force at the
// hand frame's origin: a force at the body's centre of mass plus its moment).
class PushFaults {
 public:
  PushFaults(const FaultSpec& spec, const sim::Plant& plant);
  // Sets (or clears) the applied forces for time t; true when a push acts.
  bool apply(sim::Plant& plant, double t);

 private:
  const FaultSpec& spec_;
  int body_[2] = {-1, -1};
};

// Excursion and recovery of the pushed hand: ‖p_plant − p_ref‖ of that hand around each push.
class PushMonitor {
 public:
  explicit PushMonitor(const FaultSpec& spec)
      : spec_(spec), figures_(spec.pushes.size()), below_since_(spec.pushes.size(), -1.0) {}
  // t is the time of the sample (after the step); errors per hand, m
  void sample(double t, double error_right, double error_left);
  struct Figures {
    double baseline = 0.0;   // max error over the 0.5 s before the push
    double excursion = 0.0;  // max error from the push's start until recovery
    double excursion_time = 0.0;
    std::optional<double> recovery_time;  // s after the push's end: error back under baseline + 1 mm for 0.1 s
  };
  const std::vector<Figures>& figures() const { return figures_; }

 private:
  const FaultSpec& spec_;
  std::vector<Figures> figures_;
  std::vector<double> below_since_;  // per push: since when the error is back under its threshold (< 0: not)
};

// true when t falls in a burst / skip window of cycle k (k counts control cycles from 0)
bool in_window(double start, int cycles, std::int64_t k, double dt);

}  // namespace duet::app
