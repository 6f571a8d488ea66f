#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "duet/error.hpp"
#include "duet/ik/balance.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "duet/ik/measured_pose.hpp"
#include "duet/so3.hpp"

namespace duet::ik {

std::string_view to_string(Mode m) {
  switch (m) {
    case Mode::Task: return "task";
    case Mode::Constrained: return "constrained";
    case Mode::Nullspace: return "nullspace";
    case Mode::VelocityBox: return "velocity_box";
    case Mode::Hierarchical: return "hierarchical";
  }
  return "constrained";
}

std::string_view method_name(Mode m) { return m == Mode::Task ? "weighted" : to_string(m); }

std::string_view to_string(CycleOutcome o) {
  switch (o) {
    case CycleOutcome::Solved: return "solved";
    case CycleOutcome::Relaxed: return "relaxed";
    case CycleOutcome::Held: return "held";
  }
  return "held";
}

namespace {

using Clock = std::chrono::steady_clock;
double micros(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

// pose error on SE(3) in W: [p_des − p; log(R_des Rᵀ)]
Vector6d pose_error(const Isometry3d& X_des, const Isometry3d& X) {
  Vector6d e;
  e.head<3>() = X_des.translation() - X.translation();
  e.tail<3>() = so3::log(X_des.linear() * X.linear().transpose());
  return e;
}

// the built-in blocks (blocks.hpp), then the caller's
ConstraintBlocks with_builtin_blocks(const RobotModel& model, const IKSettings& s, int frame_A, int frame_B,
                                     ConstraintBlocks extra) {
  ConstraintBlocks blocks = builtin_blocks(model, s, frame_A, frame_B);
  for (auto& b : extra) blocks.push_back(std::move(b));
  return blocks;
}

}  // namespace

BimanualIK::BimanualIK(const RobotModel& model, const IKSettings& settings, ConstraintBlocks blocks)
    : model_(model),
      settings_(settings),
      n_(model.nv()),
      frame_A_(model.frame_id(settings.frame_primary)),
      frame_B_(model.frame_id(settings.frame_secondary)),
      data_(model),
      kin_(model, frame_A_, frame_B_),
      blocks_(with_builtin_blocks(model, settings, frame_A_, frame_B_, std::move(blocks))),
      band_(dynamic_cast<BimanualBand*>(blocks_.front().get())),
      layout_(blocks_, model.nv()),
      nullspace_(model.nv()) {
  validate(settings_);
  if (band_ == nullptr) throw std::logic_error("builtin_blocks(): the bimanual band must be the first block");
  for (size_t i = 0; i < blocks_.size(); ++i)
    if (blocks_[i]->name() == "torque_speed") tn_block_ = static_cast<int>(i);
  const int m = layout_.rows(), ns = layout_.slack_columns(), ns1 = layout_.slack_columns_first();
  problem_.resize(n_, m);
  relaxed_.resize(n_ + ns1, m);
  relaxed_last_.resize(n_ + ns, m);
  level1_.resize(n_, m);
  solver_.resize(n_, m);
  relaxed_solver_.resize(n_ + ns1, m);
  relaxed_last_solver_.resize(n_ + ns, m);
  level1_solver_.resize(n_, m);
  spring_ramp_.set_duration(settings_.spring_ramp);
  spring_ramp_.reset(settings_.spring_f);  // the initial state: no ramp
  J_.setZero(12, n_);
  WJ_.setZero(12, n_);
  rhs_.setZero();
  w1_.setZero();
  qdd_posture_.setZero(n_);
  q_ref_.setZero(n_);
  qd_ref_.setZero(n_);
  qdd_ref_.setZero(n_);
  q_home_.setZero(n_);
  // the relaxed problems' constant parts: slack columns I on the relaxable rows, free slack bounds
  relaxed_.C.setZero();
  relaxed_last_.C.setZero();
  for (const BlockPlace& p : layout_.places()) {
    if (p.slack < 0) continue;
    relaxed_last_.C.block(p.offset, n_ + p.slack, p.size, p.size).setIdentity();
    if (!p.relax_last) relaxed_.C.block(p.offset, n_ + p.slack, p.size, p.size).setIdentity();
  }
  apply_settings();
  // a valid state before the first reset(): mid-range of the joint limits
  reset(0.5 * (model.q_low() + model.q_high()));
}

void BimanualIK::validate(const IKSettings& s) const {
  const char* where = "ik settings";
  auto require = [&](bool ok, const char* key, const char* what) {
    if (!ok) throw InputError(where, key, what);
  };
  require(s.dt > 0.0, "dt", "must be > 0");
  require(s.omega_n > 0.0 && s.xi > 0.0, "omega_n/xi", "must be > 0");
  require(s.joint_omega_n > 0.0 && s.joint_xi > 0.0, "joint_omega_n/joint_xi", "must be > 0");
  require(s.omega_n * s.dt < 1.0 && s.joint_omega_n * s.dt < 1.0, "omega_n",
          "omega_n dt must be < 1 (the paper: omega_n at most 1/10 of the sampling rate)");
  require((s.band_margin.array() >= 0.0).all(), "band_margin", "must be >= 0");
  require((s.delta_d.array() > 2.0 * s.band_margin.array()).all(), "delta_d", "must be > 2 band_margin on every axis");
  require((s.spring_k.array() > 0.0).all(), "spring_k", "must be > 0 on every axis");
  require(s.spring_f.allFinite(), "spring_f", "must be finite");
  require(s.spring_ramp >= 0.0 && std::isfinite(s.spring_ramp), "spring_ramp", "must be >= 0 and finite");
  require((s.K.array() >= 0.0).all() && (s.D.array() >= 0.0).all(), "K/D", "must be >= 0");
  require((s.W1_primary.array() >= 0.0).all() && (s.W1_secondary.array() >= 0.0).all(), "W1", "must be >= 0");
  require(s.W2 >= 0.0 && s.W3 >= 0.0 && s.W2 + s.W3 > 0.0, "W2/W3", "must be >= 0 with W2 + W3 > 0 (H positive definite)");
  require(s.slack_weight > 0.0, "slack_weight", "must be > 0");
  require(s.hold_damping >= 0.0, "hold_damping", "must be >= 0");
  require(s.qdd_max > 0.0, "qdd_max", "must be > 0");
  require(s.joint_limit_margin >= 0.0 && s.joint_limit_margin < 0.1, "joint_limit_margin", "must be in [0, 0.1) rad");
  require((s.W_relative.array() >= 0.0).all(), "W_relative", "must be >= 0");
  require(s.velocity_box_gain > 0.0 && s.velocity_box_gain * s.dt <= 1.0, "velocity_box_gain",
          "must be > 0 with gain dt <= 1");
  require(s.dls_damping > 0.0 && s.dls_threshold > 0.0, "dls_damping/dls_threshold", "must be > 0");
  require(s.hierarchy_tolerance >= 0.0 && s.hierarchy_regularization > 0.0, "hierarchy",
          "tolerance must be >= 0 and regularization > 0");
  require(s.tn_knee >= 0.0 && s.tn_knee < 1.0, "tn_knee", "must be in [0, 1)");
  require(s.tn_headroom >= 0.0 && s.tn_headroom < 1.0, "tn_headroom", "must be in [0, 1)");
  const auto& sc = s.self_collision;
  require(sc.safety_distance >= 0.0 && sc.influence_distance > sc.safety_distance, "self_collision",
          "needs 0 <= safety_distance < influence_distance");
  require(sc.omega_n > 0.0 && sc.xi > 0.0 && sc.omega_n * s.dt < 1.0, "self_collision.omega_n/xi",
          "must be > 0 with omega_n dt < 1");
  require(s.balance.margin >= 0.0 && std::isfinite(s.balance.margin), "balance.margin", "must be >= 0 and finite");
  if (const std::string polygon = support_polygon_error(s.balance.support, s.balance.margin); !polygon.empty())
    throw InputError(where, "balance.support", polygon);
  require(s.frame_primary == settings_.frame_primary && s.frame_secondary == settings_.frame_secondary, "frames",
          "the hand frames are fixed at construction");
}

void BimanualIK::apply_settings() {
  const IKSettings& s = settings_;
  for (auto& b : blocks_) b->configure(s);
  set_band_spring();
  kin_.exact_orientation_map = s.exact_orientation_map;
  solver_.settings = s.qp;
  relaxed_solver_.settings = s.qp;
  relaxed_last_solver_.settings = s.qp;
  level1_solver_.settings = s.qp;
  nullspace_.damping = s.dls_damping;
  nullspace_.threshold = s.dls_threshold;
  for (qp::Problem* p : {&relaxed_, &relaxed_last_}) {
    const int ns = p->n() - n_;
    p->H.setZero();
    p->H.block(n_, n_, ns, ns).diagonal().setConstant(s.slack_weight);
    p->g.setZero();
  }
  if (s.relative_target) {
    T_AB_ = *s.relative_target;
    have_T_ = true;
  }
  kin_.set_R_star(T_AB_.linear());
  band_->set_R_star(T_AB_.linear());
  BimanualRows& band = band_->rows();
  band.d_star.head<3>() = T_AB_.translation();
  band.d_star.tail<3>().setZero();
}

void BimanualIK::set_settings(const IKSettings& settings) {
  validate(settings);
  const bool was_engaged = spring_engaged();
  settings_ = settings;
  update_spring(was_engaged);
  apply_settings();
  update_relative_pose();
}

void BimanualIK::set_mode(Mode m) {
  const bool was_engaged = spring_engaged();
  settings_.mode = m;
  update_spring(was_engaged);
}

void BimanualIK::set_bimanual(bool on) {
  const bool was_engaged = spring_engaged();
  settings_.bimanual = on;
  update_spring(was_engaged);
}

void BimanualIK::update_spring(bool was_engaged) {
  // (23)'s f: while the spring does not act it is the commanded one (nothing uses it); on engaging
  // it starts from 0 (no spring force before), on a new commanded f from where it is
  spring_ramp_.set_duration(settings_.spring_ramp);
  if (!spring_engaged()) {
    spring_ramp_.reset(settings_.spring_f);
  } else if (!was_engaged) {
    spring_ramp_.reset(Vector6d::Zero());
    spring_ramp_.retarget(settings_.spring_f);
  } else {
    spring_ramp_.retarget(settings_.spring_f);
  }
  set_band_spring();
}

void BimanualIK::set_band_spring() {
  // (23)'s f and, while it ramps, its rates: the band (24)-(25) moves with them
  BimanualRows& band = band_->rows();
  band.spring_f = spring_ramp_.value();
  band.spring_f_dot = spring_ramp_.rate();
  band.spring_f_ddot = spring_ramp_.accel();
}

void BimanualIK::set_tolerance(const Vector6d& delta_d) {
  IKSettings s = settings_;
  s.delta_d = delta_d;
  set_settings(s);
}

void BimanualIK::set_spring(const Vector6d& f, const Vector6d& k) {
  IKSettings s = settings_;
  s.spring_f = f;
  s.spring_k = k;
  set_settings(s);
}

void BimanualIK::set_relative_target(const Isometry3d& T_AB) {
  IKSettings s = settings_;
  s.relative_target = T_AB;
  set_settings(s);
}

void BimanualIK::capture_relative_target() { set_relative_target(X_ref_A_.inverse() * X_ref_B_); }

Isometry3d BimanualIK::relative_target_spring() const {
  // (23) on SE(3): d*_p + f_p ⊘ k_p and R* exp(f_o ⊘ k_o), so that d_o = f_o ⊘ k_o at the target;
  // f is the ramp's (the commanded one once engaged)
  const Vector6d shift = spring_ramp_.value().cwiseQuotient(settings_.spring_k);
  Isometry3d T = T_AB_;
  T.translation() += shift.head<3>();
  T.linear() = T_AB_.linear() * so3::exp(shift.tail<3>());
  return T;
}

void BimanualIK::reset(const Eigen::Ref<const VectorXd>& q0) {
  if (q0.size() != n_) throw InputError("ik reset", "q0", "needs one value per QP joint");
  if (!q0.allFinite()) throw InputError("ik reset", "q0", "must be finite");
  q_ref_ = q0;
  qd_ref_.setZero();
  qdd_ref_.setZero();
  q_home_ = q0;
  spring_ramp_.reset(settings_.spring_f);  // at rest: no ramp under way
  set_band_spring();
  solver_.reset();
  relaxed_solver_.reset();
  relaxed_last_solver_.reset();
  level1_solver_.reset();
  update_relative_pose();
  if (!settings_.relative_target) {
    T_AB_ = X_ref_A_.inverse() * X_ref_B_;
    have_T_ = true;
    apply_settings();
    update_relative_pose();
  }
  X_des_B_used_ = X_ref_B_;
  report_ = CycleReport{};
  report_.d = d_;
  report_.d_low = d_low();
  report_.d_high = d_high();
  report_.margin = margin();
}

Vector6d BimanualIK::margin() const { return band_margin(d_, d_low(), d_high()); }

void BimanualIK::update_relative_pose() {
  forward_kinematics(model_, data_, q_ref_, qd_ref_);
  kin_.compute(model_, data_, qd_ref_);
  d_ = kin_.d();
  X_ref_A_ = kin_.X_WA();
  X_ref_B_ = kin_.X_WB();
}

void BimanualIK::build_objective(const HandTargets& desired) {
  const IKSettings& s = settings_;
  // (27): the secondary follows the primary through T (with the spring shift) when bimanual is on
  Vector6d V_des_B;
  if (s.bimanual) {
    const Isometry3d T = relative_target_spring();
    X_des_B_used_ = desired.X_des_primary * T;
    // the velocity of a frame rigidly attached to the primary's target
    const Vector3d r = desired.X_des_primary.linear() * T.translation();
    V_des_B.head<3>() = desired.V_des_primary.head<3>() + desired.V_des_primary.tail<3>().cross(r);
    V_des_B.tail<3>() = desired.V_des_primary.tail<3>();
    if (spring_ramp_.ramping()) {
      // T moves with f(t) (23): + R_A ṫ, ṫ = ḟ_p ⊘ k_p, and + R_A R* J_l(φ) φ̇, φ = f_o ⊘ k_o
      const Vector6d shift = spring_ramp_.value().cwiseQuotient(s.spring_k);
      const Vector6d shift_dot = spring_ramp_.rate().cwiseQuotient(s.spring_k);
      const Matrix3d& R_A = desired.X_des_primary.linear();
      V_des_B.head<3>() += R_A * shift_dot.head<3>();
      V_des_B.tail<3>() += R_A * T_AB_.linear() * (so3::left_jacobian(shift.tail<3>()) * shift_dot.tail<3>());
    }
  } else {
    X_des_B_used_ = desired.X_des_secondary;
    V_des_B = desired.V_des_secondary;
  }

  // (26)/(28): ẍ_cmd = K(x_des − x_ref,pre) + D(ẋ_des − ẋ_ref,pre), minus J̇q̇ (29)
  rhs_.head<6>() = s.K.cwiseProduct(pose_error(desired.X_des_primary, X_ref_A_)) +
                   s.D.cwiseProduct(desired.V_des_primary - kin_.V_WA()) - kin_.bias_A();
  rhs_.tail<6>() = s.K.cwiseProduct(pose_error(X_des_B_used_, X_ref_B_)) + s.D.cwiseProduct(V_des_B - kin_.V_WB()) -
                   kin_.bias_B();
  J_.topRows<6>() = kin_.J_A();
  J_.bottomRows<6>() = kin_.J_B();
  w1_.head<6>() = s.W1_primary;
  w1_.tail<6>() = s.W1_secondary;

  // (31): ½q̈ᵀHq̈ + gᵀq̈ with H = JᵀW1J + W2 + W3, g = −JᵀW1 rhs − W2 q̈_ref,pre − W3 q̈_posture
  WJ_.noalias() = w1_.asDiagonal() * J_;
  problem_.H.noalias() = J_.transpose() * WJ_;
  problem_.H.diagonal().array() += s.W2 + s.W3;
  qdd_posture_ = s.posture_kp * (q_home_ - q_ref_) - s.posture_kd * qd_ref_;
  problem_.g = -s.W2 * qdd_ref_ - s.W3 * qdd_posture_;
  problem_.g.noalias() -= WJ_.transpose() * rhs_;
  add_relative_objective();
}

void BimanualIK::build_constraints(CycleReport& r) {
  // each block into its slice at the reference state: (21)-(25) rows, (34)-(35) rows, (32)-(33)
  // bounds, then the caller's; an inactive block's slice free
  const CycleState state{model_, data_, q_ref_, qd_ref_, kin_, settings_};
  r.lookahead_conflicts = 0;
  relaxable_active_ = relax_last_active_ = false;
  const std::vector<BlockPlace>& places = layout_.places();
  for (size_t i = 0; i < places.size(); ++i) {
    ConstraintBlock& block = *blocks_[i];
    BlockSlice slice(problem_, places[i]);
    if (block.active(state)) {
      block.compute(state, slice, r);
      relaxable_active_ = relaxable_active_ || places[i].slack >= 0;
      relax_last_active_ = relax_last_active_ || places[i].relax_last;
    } else {
      slice.set_free();
    }
  }
}

// the report's start-of-cycle part: the reference relative pose and its band, nothing solved yet
CycleReport& BimanualIK::begin_report() {
  CycleReport& r = report_;
  r.d = d_;
  r.d_low = d_low();
  r.d_high = d_high();
  r.margin = margin();
  r.iterations = 0;
  r.max_slack = 0.0;
  r.band_slack.setZero();
  r.torque_slack = 0.0;
  r.torque_slack_joint = -1;
  r.relaxed_status = qp::Status::Invalid;
  r.self_collision_rows = r.self_collision_unrowed = 0;
  r.self_collision_min_distance = 0.0;
  r.self_collision_pair = -1;
  r.level1_status = qp::Status::Invalid;
  return r;
}

const CycleReport& BimanualIK::step(const HandTargets& desired) {
  const auto t_start = Clock::now();
  CycleReport& r = begin_report();

  build_objective(desired);
  build_constraints(r);

  // q̈ by the method (core/src/ik_methods.cpp)
  const auto t_solve = Clock::now();
  bool have_qdd = false;
  switch (settings_.mode) {
    case Mode::Nullspace: have_qdd = solve_nullspace(r); break;
    case Mode::Hierarchical: have_qdd = solve_hierarchical(r); break;
    default: have_qdd = solve_qp(r); break;
  }
  r.solve_time_us = micros(Clock::now() - t_solve);
  if (!have_qdd) {
    // hold: damp the reference velocity; the next cycle starts the solver cold
    qdd_ref_ = -settings_.hold_damping * qd_ref_;
    r.outcome = CycleOutcome::Held;
    r.active_rows = 0;
    r.active_bounds = 0;
    solver_.reset();
    relaxed_solver_.reset();
    relaxed_last_solver_.reset();
    level1_solver_.reset();
  }

  integrate();
  r.cycle_time_us = micros(Clock::now() - t_start);
  return r;
}

const CycleReport& BimanualIK::hold() {
  const auto t_start = Clock::now();
  CycleReport& r = begin_report();
  r.status = qp::Status::Invalid;
  r.outcome = CycleOutcome::Held;
  r.active_rows = r.active_bounds = r.lookahead_conflicts = 0;
  r.solve_time_us = 0.0;
  qdd_ref_ = -settings_.hold_damping * qd_ref_;  // the solver's working set is kept for the next cycle
  integrate();
  r.cycle_time_us = micros(Clock::now() - t_start);
  return r;
}

void BimanualIK::integrate() {
  // q_ref += q̇_ref,old Δt + ½q̈Δt²; q̇_ref += q̈Δt
  const double dt = settings_.dt;
  q_ref_ += dt * qd_ref_ + (0.5 * dt * dt) * qdd_ref_;
  qd_ref_ += dt * qdd_ref_;
  update_relative_pose();
  // the spring's f (23) at the next cycle
  spring_ramp_.advance(dt);
  set_band_spring();
}

}  // namespace duet::ik
