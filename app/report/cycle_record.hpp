#pragma once
// One control cycle of a run, as the closed loop leaves it: what the log writes, the run metrics
// count and the frame scheduler draws. Plain data, sized once (the vectors have the QP's joint
// count from the first cycle on), copied into nothing.

#include <cstdint>
#include <vector>

#include "duet/ik/bimanual_ik.hpp"
#include "duet/sim/scene_data.hpp"
#include "duet/types.hpp"

namespace duet::app {

// Bits of the log's `fault` column
enum FaultBit : unsigned {
  kFaultDropped = 1,     // the sensor packet of this cycle was lost (the last one is used)
  kFaultNonFinite = 2,   // the reading had a NaN / inf
  kFaultPush = 4,        // an external force acts on a hand
  kFaultSkipped = 8,     // the controller skipped this cycle
  kFaultWeakClamp = 16,  // the weak actuator cut the stabilizer's torque
};

// the controller's reaction to a cycle's faults (log column `reaction`)
enum class Reaction : int {
  none = 0,
  hold_last = 1,  // a lost sensor packet: the last reading is used
  safe_hold = 2,  // a non-finite reading: the IK holds (damping) on the last finite reading
};

// the self-collision figures of a cycle (docs/self_collision.md): the smallest proxy distance (m)
// and its pair (index into the collision model's pairs) at the reference and at the plant, MuJoCo's
// self-contacts after the step, and the rows the IK's block gave
struct SelfCollisionFigures {
  double d_ref = 0.0, d_plant = 0.0;
  int pair_ref = -1, pair_plant = -1;
  int contacts = 0;
  int rows = 0;
  Vector3d p_a_plant = Vector3d::Zero(), p_b_plant = Vector3d::Zero();  // the plant's closest surface points, base frame
};

struct CycleRecord {
  std::int64_t k = 0;  // control cycle, from 0
  double t = 0.0;      // s: the time after the cycle's plant step, (k + 1) dt
  int phase = 0;       // index into the scenario's phases
  bool measure = false;  // the phase takes the object's force statistics
  // false when the cycle failed (non-finite τ, plant step): only its fault bits are filled in
  bool complete = true;

  // poses in the base frame (the controller's W): desired, reference (FK of q_ref), measured
  Isometry3d X_des_A = Isometry3d::Identity(), X_des_B = Isometry3d::Identity();
  Isometry3d X_ref_A = Isometry3d::Identity(), X_ref_B = Isometry3d::Identity();
  Isometry3d X_A = Isometry3d::Identity(), X_B = Isometry3d::Identity();

  // the relative pose against the band [d_low, d_high] (centre = its middle), reference and plant
  Vector6d d_low = Vector6d::Zero(), d_high = Vector6d::Zero();
  Vector6d err_ref = Vector6d::Zero(), err_plant = Vector6d::Zero();        // d − centre
  Vector6d margin_ref = Vector6d::Zero(), margin_plant = Vector6d::Zero();  // min(d − d_low, d_high − d)
  bool bimanual = true;
  ik::Mode mode = ik::Mode::Constrained;

  // the IK's report; `skipped` cycles ran no controller (their report is the cycle before's)
  bool skipped = false;
  qp::Status qp_status = qp::Status::Invalid;
  ik::CycleOutcome outcome = ik::CycleOutcome::Solved;
  int iterations = 0, active = 0;  // active rows + bounds
  Vector6d band_slack = Vector6d::Zero();  // the band rows' slack of a relaxed cycle (CycleReport)
  double torque_slack = 0.0;               // the T-N rows' largest |slack| (N·m) and its joint (−1: none)
  int torque_slack_joint = -1;
  double solve_us = 0.0, cycle_us = 0.0;

  unsigned fault = 0;  // FaultBit flags
  Reaction reaction = Reaction::none;
  bool solved() const { return !skipped && reaction != Reaction::safe_hold; }  // the IK really solved

  // the stabilizer's torque (QP joints) and where it met the T-N curve
  VectorXd tau;
  bool saturated = false;
  std::vector<std::uint8_t> saturated_joint;  // per QP joint

  VectorXd q_ref;    // the IK's reference after the cycle
  VectorXd q_plant;  // the plant's joint positions after the step
  // rad: the angle of the plant base's z axis from the world's vertical after the step (the wheeled
  // base tips over when the robot's centre of mass leaves its wheels and casters)
  double base_tilt = 0.0;
  VectorXd qd_plant;  // the plant's joint speeds at the cycle's start (where its T-N curve cut τ)

  bool has_object = false;
  sim::ObjectFigures object;
  Vector6d spring_f = Vector6d::Zero();  // the commanded spring force f of (23)

  bool has_self_collision = false;  // the run monitors self-collision
  SelfCollisionFigures self_collision;
};

}  // namespace duet::app
