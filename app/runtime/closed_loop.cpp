#include "closed_loop.hpp"

#include "collision_spec.hpp"
#include "duet/ik/balance.hpp"
#include "duet/ik/measured_pose.hpp"
#include "duet/ik/self_collision.hpp"
#include "paths.hpp"

namespace duet::app {
namespace {

// The plant as the run has it, before anything reads it: its physics step h = Δt / substeps
// (docs/fidelity.md; the scene object sizes its force window by it) and the model error of
// faults.model_error (docs/faults.md).
RobotSetup& prepare_plant(RobotSetup& robot, const Scenario& s) {
  robot.plant.set_timestep(s.ik.dt / s.substeps);
  robot.plant.set_self_contacts(s.plant_self_contacts);
  apply_model_error(s.faults.model_error, robot.qp_set, robot.plant);
  return robot;
}

// K_p = ω², K_d = 2ω per joint: stabilizer.omega on the arms and wrists, stabilizer.omega_torso on
// the torso joints, whose loop carries the upper body on the wheeled base (docs/controller.md)
control::StabilizerGains stabilizer_gains(const RobotModel& model, const Scenario& s) {
  control::StabilizerGains g = control::StabilizerGains::uniform(model.nv(), s.stabilizer_omega);
  for (int i = 0; i < model.nv(); ++i) {
    const double w = of_class(model.joint_names()[static_cast<std::size_t>(i)], s.stabilizer_omega_torso,
                              s.stabilizer_omega, s.stabilizer_omega);
    g.Kp[i] = w * w;
    g.Kd[i] = 2.0 * w;
  }
  return g;
}

// models/self_collision.yaml's proxies and pairs on the controller's model, when monitored
std::unique_ptr<collision::CollisionModel> load_self_collision(const Scenario& s, const RobotModel& model) {
  if (!s.self_collision_monitored()) return nullptr;
  const std::string path = data_path(s.self_collision_model).string();
  const collision::CollisionSpec spec = read_collision_spec(path);
  try {
    return std::make_unique<collision::CollisionModel>(collision::CollisionModel::from_urdf(model, spec));
  } catch (const InputError& e) {
    // a link the URDF does not have: named with the spec's file, the URDF after it
    std::string what = e.what();
    if (what.rfind(e.where() + ": ", 0) == 0) what = what.substr(e.where().size() + 2);
    throw InputError(path, "", what + " (" + e.where() + ")");
  }
}

// the IK's blocks beyond the built-in ones: the self-collision and the balance rows when enabled at
// set-up
ik::ConstraintBlocks extra_blocks(const Scenario& s, const RobotModel& model, const collision::CollisionModel* cm) {
  ik::ConstraintBlocks blocks;
  if (s.ik.self_collision.enabled) blocks.push_back(std::make_unique<ik::SelfCollisionBlock>(model, *cm));
  if (s.ik.balance.enabled) blocks.push_back(std::make_unique<ik::BalanceBlock>(model));
  return blocks;
}

}  // namespace

ClosedLoop::ClosedLoop(const Scenario& s, RobotSetup& robot)
    : s_(s),
      robot_(prepare_plant(robot, s)),
      self_collision_(load_self_collision(s, robot.model)),
      ik_(robot.model, s.ik_settings(), extra_blocks(s, robot.model, self_collision_.get())),
      stabilizer_(robot.model, stabilizer_gains(robot.model, s)),
      object_(sim::make_scene_object(s.object, robot.plant)),
      sensors_(s.faults, robot.qp_joints, s.seed, s.ik.dt),
      actuators_(s.faults, robot.qp_joints, robot.model.tau_max(), robot.model.qd_max(), ik_.settings().tn_knee),
      pushes_(s.faults, robot.plant) {
  stabilizer_.set_friction_compensation(s.stabilizer_friction_compensation);
  ik_.reset(robot.q_home_qp);
  const int n = robot.model.nv();
  for (VectorXd* v : {&q_, &qd_, &q_true_, &qd_true_, &q_good_, &qd_good_, &rec_.tau, &rec_.q_ref, &rec_.q_plant, &rec_.qd_plant})
    v->resize(n);
  rec_.saturated_joint.assign(static_cast<std::size_t>(n), 0);
  robot.plant.read_q(robot.qp_set, q_good_);  // the last finite reading: at power-on, the start state
  robot.plant.read_qd(robot.qp_set, qd_good_);
  rec_.has_object = object_ != nullptr;
  if (self_collision_) {
    self_collision_monitor_ = std::make_unique<SelfCollisionMonitor>(robot.model, *self_collision_);
    rec_.has_self_collision = true;
  }
  rec_.X_des_A = ik_.X_ref_primary();
  rec_.X_des_B = ik_.X_ref_secondary();
}

const CycleRecord& ClosedLoop::initial_record() {
  rec_.t = 0.0;
  rec_.X_ref_A = ik_.X_ref_primary();
  rec_.X_ref_B = ik_.X_ref_secondary();
  rec_.d_low = ik_.d_low();
  rec_.d_high = ik_.d_high();
  rec_.err_ref.setZero();
  rec_.bimanual = ik_.settings().bimanual;
  rec_.mode = ik_.settings().mode;
  rec_.q_ref = ik_.q_ref();
  rec_.spring_f = ik_.settings().spring_f;
  if (self_collision_monitor_) {
    robot_.plant.read_q(robot_.qp_set, rec_.q_plant);
    self_collision_monitor_->measure(rec_.q_ref, rec_.q_plant, robot_.plant, rec_.self_collision);
  }
  return rec_;
}

unsigned ClosedLoop::read_sensors(std::int64_t k) {
  // the joint sensors, through their faults; a non-finite reading is never used
  robot_.plant.read_q(robot_.qp_set, q_true_);
  robot_.plant.read_qd(robot_.qp_set, qd_true_);
  rec_.qd_plant = qd_true_;
  const unsigned fault = sensors_.read(k, q_true_, qd_true_, q_, qd_);
  if (fault & kFaultNonFinite) {
    q_ = q_good_, qd_ = qd_good_;
    rec_.reaction = Reaction::safe_hold;
  } else {
    q_good_ = q_, qd_good_ = qd_;
    if (fault & kFaultDropped) rec_.reaction = Reaction::hold_last;
  }
  return fault;
}

bool ClosedLoop::control(const ik::HandTargets& targets, double t) {
  // IK, Fig. 3(b): while blind the reference holds (damping) instead of moving on
  rec_.reaction == Reaction::safe_hold ? ik_.hold() : ik_.step(targets);
  rec_.X_des_B = ik_.settings().bimanual ? ik_.X_des_secondary_used() : targets.X_des_secondary;

  // stabilizer, Fig. 3(c), on the reading; a weaker actuator delivers less; other joints hold
  stabilizer_.compute(ik_.q_ref(), ik_.qd_ref(), ik_.qdd_ref(), q_, qd_, rec_.tau);
  rec_.saturated = stabilizer_.saturated();
  for (std::size_t i = 0; i < rec_.saturated_joint.size(); ++i)
    rec_.saturated_joint[i] = stabilizer_.saturated(static_cast<Eigen::Index>(i));
  if (actuators_.apply(qd_true_, rec_.tau)) rec_.fault |= kFaultWeakClamp;
  if (!rec_.tau.allFinite()) {  // the stabilizer maps NaN to 0: this is a bug, not a fault
    failure_ = "non-finite torque from the stabilizer at t = " + std::to_string(t) + " s";
    return false;
  }
  robot_.hold_other_joints(stabilizer_.commanded_acceleration());
  robot_.plant.set_torques(robot_.qp_set, rec_.tau);
  return true;
}

const CycleRecord& ClosedLoop::step(std::int64_t k, const ik::HandTargets& targets, int phase, bool measure) {
  const double t = static_cast<double>(k) * s_.ik.dt;
  rec_.k = k;
  rec_.t = t + s_.ik.dt;
  rec_.phase = phase;
  rec_.measure = measure;
  rec_.complete = false;
  rec_.X_des_A = targets.X_des_primary;

  // a skipped cycle: no controller at all, the plant keeps the last torque (zero-order hold)
  rec_.skipped = false;
  for (const SkippedCycles& w : s_.faults.skips) rec_.skipped = rec_.skipped || in_window(w.start, w.cycles, k, s_.ik.dt);
  rec_.fault = rec_.skipped ? kFaultSkipped : 0u;
  rec_.reaction = Reaction::none;
  rec_.saturated = false;
  if (!rec_.skipped) {
    rec_.fault |= read_sensors(k);
    if (!control(targets, t)) return rec_;
  }
  const ik::CycleReport& rep = ik_.report();
  rec_.qp_status = rep.status;
  rec_.outcome = rep.outcome;
  rec_.iterations = rep.iterations;
  rec_.band_slack = rep.band_slack;
  rec_.torque_slack = rep.torque_slack;
  rec_.torque_slack_joint = rep.torque_slack_joint;
  rec_.active = rep.active_rows + rep.active_bounds;
  rec_.solve_us = rep.solve_time_us;
  rec_.cycle_us = rep.cycle_time_us;
  rec_.self_collision.rows = rep.self_collision_rows;

  if (pushes_.apply(robot_.plant, t)) rec_.fault |= kFaultPush;
  const sim::StepStatus st = robot_.plant.step(s_.substeps);
  if (!st.ok()) {
    failure_ = sim::describe(st);
    return rec_;
  }
  if (object_) {
    object_->update(robot_.plant, t + s_.ik.dt);
    rec_.object = object_->figures();
  }
  measure_after_step();
  rec_.complete = true;
  return rec_;
}

void ClosedLoop::measure_after_step() {
  // measurements after the step (time t + dt), in the base frame (the controller's W)
  rec_.X_A = robot_.plant.hand_pose_base(sim::Hand::right);
  rec_.X_B = robot_.plant.hand_pose_base(sim::Hand::left);
  rec_.base_tilt = std::acos(std::clamp(robot_.plant.base_pose().linear()(2, 2), -1.0, 1.0));
  rec_.X_ref_A = ik_.X_ref_primary();
  rec_.X_ref_B = ik_.X_ref_secondary();
  rec_.d_low = ik_.d_low();
  rec_.d_high = ik_.d_high();
  const Vector6d center = 0.5 * (rec_.d_low + rec_.d_high);
  const Vector6d d_plant = ik::relative_pose(rec_.X_A, rec_.X_B, ik_.relative_target().linear());
  rec_.err_ref = ik_.d() - center;
  rec_.err_plant = d_plant - center;
  rec_.margin_ref = ik_.margin();
  rec_.margin_plant = ik::band_margin(d_plant, rec_.d_low, rec_.d_high);
  rec_.bimanual = ik_.settings().bimanual;
  rec_.mode = ik_.settings().mode;
  rec_.spring_f = ik_.settings().spring_f;
  rec_.q_ref = ik_.q_ref();
  robot_.plant.read_q(robot_.qp_set, rec_.q_plant);
  if (self_collision_monitor_) self_collision_monitor_->measure(rec_.q_ref, rec_.q_plant, robot_.plant, rec_.self_collision);
}

}  // namespace duet::app
