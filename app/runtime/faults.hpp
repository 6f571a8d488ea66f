#pragma once
// Run-time faults (docs/faults.md): what the sensors, the actuators and the world do wrong during a
// run, set in a scenario's `faults:` section (its data and reader: app/schema/fault_spec.hpp). The
// controller's reactions are in closed_loop.cpp:
//
//   joint sensors  true q, q̇ → + Gaussian noise → delay line (latency) → packet loss (hold last)
//                  → non-finite bursts → [controller] a non-finite reading is never used: the IK
//                  holds (damping, q̈_ref = −c q̇_ref) and the stabilizer uses the last finite reading
//   actuators      the stabilizer's τ → a weaker T-N curve on chosen joints → MuJoCo
//   world          external forces on a hand (push); skipped control cycles (the plant keeps the
//                  last torque)
//
// Everything is sized at construction: nothing here allocates inside the control cycle.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "cycle_record.hpp"
#include "duet/sim/plant.hpp"
#include "duet/types.hpp"
#include "fault_spec.hpp"

namespace duet::app {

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

// faults.model_error on the plant, before the run: its mjModel's link masses and inertias scaled
// per class, the payloads added, the QP joints' friction loss and damping scaled; then MuJoCo's
// derived constants (mj_setConst) and the state (mj_forward) follow. The controller's model is not
// touched. The class of a body is that of the nearest QP joint between it and the root
// (of_class); a body with none (the base, the wheels) keeps its mass.
void apply_model_error(const ModelError& e, const sim::JointSet& qp_joints, sim::Plant& plant);

// true when t falls in a burst / skip window of cycle k (k counts control cycles from 0)
bool in_window(double start, int cycles, std::int64_t k, double dt);

// the value of a controller joint's class: torso_*, *_wrist_*, the other arm joints (the sensor
// noise, the model error's masses and the stabilizer's torso gain go by it)
double of_class(const std::string& joint, double torso, double arm, double wrist);

}  // namespace duet::app
