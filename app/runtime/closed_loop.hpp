#pragma once
// The closed loop of one scenario (SPEC §2, §5): IK, stabilizer, plant and the fault channel
// between them (docs/faults.md). One call of step() is one control period dt:
//
//   sensors   true q, q̇ → SensorChannel (noise, latency, drops, non-finite bursts); a non-finite
//             reading is never used: the IK holds (damping) on the last finite reading
//   IK        q̈_ref, q̇_ref, q_ref <- BimanualIK::step(x_des)                Fig. 3(b)
//   τ         stabilizer(q_ref, q̇_ref, q̈_ref; measured q, q̇)                 Fig. 3(c)
//             → a weaker T-N curve on chosen joints; other joints (wheels, head, hand, gripper): PD
//   plant     pushes on the hands, `substeps` MuJoCo steps, the scene object
//   record    poses, relative-pose errors and margins, the QP's report, fault bits, τ, object
//
// A skipped cycle (faults.skip) runs no controller: the plant keeps the last torque. Set-up throws
// InputError; step() never throws: a non-finite torque or a failed plant step ends the run with
// failed() and failure() (the record of that cycle is not complete). Nothing allocates in step().

#include <memory>
#include <string>

#include "cycle_record.hpp"
#include "duet/control/stabilizer.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "duet/sim/scene_object.hpp"
#include "faults.hpp"
#include "robot_setup.hpp"
#include "scenario.hpp"
#include "self_collision_monitor.hpp"

namespace duet::app {

class ClosedLoop {
 public:
  // `robot` and `scenario` must outlive the loop; the scenario's object is made in `robot`'s plant,
  // whose physics step becomes dt / substeps
  ClosedLoop(const Scenario& scenario, RobotSetup& robot);

  // One control cycle k (t = k dt) towards `targets` (HandTargets::X_des_secondary is ignored while
  // the bimanual task is on: the IK's own (27) target is used). `phase` and `measure` go into the
  // record as given.
  const CycleRecord& step(std::int64_t k, const ik::HandTargets& targets, int phase, bool measure);
  bool failed() const { return !failure_.empty(); }
  const std::string& failure() const { return failure_; }

  // the state before the first cycle, as a record (t = 0, desired = reference, no error)
  const CycleRecord& initial_record();
  const CycleRecord& record() const { return rec_; }

  // the self-collision model, or nullptr when the scenario does not monitor it
  const collision::CollisionModel* self_collision() const { return self_collision_.get(); }
  ik::BimanualIK& ik() { return ik_; }
  const ik::BimanualIK& ik() const { return ik_; }
  sim::SceneObject* object() { return object_.get(); }
  sim::Plant& plant() { return robot_.plant; }
  // the desired hand poses of the last cycle (the anchors of a phase that starts now)
  const Isometry3d& X_des_A() const { return rec_.X_des_A; }
  const Isometry3d& X_des_B() const { return rec_.X_des_B; }

 private:
  unsigned read_sensors(std::int64_t k);   // → q_, q̇_ (the last finite reading when blind)
  bool control(const ik::HandTargets& targets, double t);  // IK, stabilizer, actuators → τ; false: non-finite τ
  void measure_after_step();               // the record's poses, errors, margins

  const Scenario& s_;
  RobotSetup& robot_;
  // the self-collision model, when the scenario monitors self-collision (before ik_: its block uses it)
  std::unique_ptr<collision::CollisionModel> self_collision_;
  ik::BimanualIK ik_;
  std::unique_ptr<SelfCollisionMonitor> self_collision_monitor_;
  control::InverseDynamicsStabilizer stabilizer_;
  std::unique_ptr<sim::SceneObject> object_;
  SensorChannel sensors_;
  ActuatorFaults actuators_;
  PushFaults pushes_;
  VectorXd q_, qd_, q_true_, qd_true_, q_good_, qd_good_;
  CycleRecord rec_;
  std::string failure_;
};

}  // namespace duet::app
