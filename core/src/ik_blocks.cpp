#include <memory>

#include "duet/ik/bimanual_ik.hpp"
#include "duet/ik/blocks.hpp"

namespace duet::ik {

namespace {

// the damper (5)-(6) and its discrete-time rows, on d (21)-(22) and on q (32)-(33)
template <class Rows>
void set_damper(Rows& rows, double omega_n, double xi, const IKSettings& s) {
  rows.omega_n = omega_n;
  rows.xi = xi;
  rows.lookahead = s.lookahead;
  rows.dt = s.dt;
}

}  // namespace

// ---- bimanual (21)-(25) -------------------------------------------------------------------------

BimanualBand::BimanualBand(const RobotModel& model, int frame_A, int frame_B)
    : rows_(model.nv()), box_(model.nv()), scratch_(model), kin_scratch_(model, frame_A, frame_B), q_scratch_(VectorXd::Zero(model.nv())) {}

void BimanualBand::configure(const IKSettings& s) {
  set_damper(rows_, s.omega_n, s.xi, s);  // Table II
  rows_.delta_d = s.delta_d;              // the band (3)-(4)
  rows_.spring_k = s.spring_k;            // (23)
  rows_.margin = s.band_margin;
  box_.lambda = s.velocity_box_gain;
  box_.dt = s.dt;
  kin_scratch_.exact_orientation_map = s.exact_orientation_map;
}

bool BimanualBand::active(const CycleState& state) const {
  return state.settings.mode == Mode::Constrained || state.settings.mode == Mode::VelocityBox;
}

void BimanualBand::compute(const CycleState& state, BlockSlice out, CycleReport& report) {
  if (state.settings.mode == Mode::VelocityBox) {
    // the velocity box about the band (3)-(4), (23)-(25), in place of the damper's rows
    box_.compute(state.kin, rows_.d_low(), rows_.d_high());
    out.C().topRows<6>() = box_.A();
    out.lower().head<6>() = box_.lower();
    out.upper().head<6>() = box_.upper();
    return;
  }
  // (21)-(22): damper on d minus the drift, on the rows G(X − Y)
  rows_.compute(state.kin);
  if (state.settings.drift == DriftMethod::Numerical) {
    // the drift by a central difference along q̇ replaces the analytic one the bounds were built with
    Vector6d rel_drift, drift;
    relative_drift_numeric(state.model, scratch_, kin_scratch_, state.q, state.qd, q_scratch_, rel_drift, drift);
    const Vector6d correction = state.kin.drift() - drift;
    out.lower().head<6>() = rows_.lower() + correction;
    out.upper().head<6>() = rows_.upper() + correction;
  } else {
    out.lower().head<6>() = rows_.lower();
    out.upper().head<6>() = rows_.upper();
  }
  out.C().topRows<6>() = rows_.A();
  report.lookahead_conflicts += rows_.lookahead_conflicts();
}

// ---- T-N (34)-(35) ------------------------------------------------------------------------------

namespace {

// the QP plans on the actuator's T-N curve shrunk by the headroom: τ_max and q̇_max times this
double planning_scale(const IKSettings& s) { return 1.0 - s.tn_headroom; }

// the curve the QP plans with: the actuator's, shrunk by the headroom
TorqueSpeedRows planning_curve(const RobotModel& model, const IKSettings& s) {
  const double scale = planning_scale(s);
  return TorqueSpeedRows(scale * model.tau_max(), scale * model.qd_max(), VectorXd::Constant(model.nv(), s.tn_knee));
}

}  // namespace

TorqueSpeedBlock::TorqueSpeedBlock(const RobotModel& model, const IKSettings& s)
    : model_(model), knee_(s.tn_knee), headroom_(s.tn_headroom), rows_(planning_curve(model, s)) {}

void TorqueSpeedBlock::configure(const IKSettings& s) {
  if (s.tn_knee != knee_ || s.tn_headroom != headroom_) {
    rows_ = planning_curve(model_, s);
    knee_ = s.tn_knee;
    headroom_ = s.tn_headroom;
  }
  rows_.include_h = s.torque_include_h;
}

bool TorqueSpeedBlock::active(const CycleState& state) const { return state.settings.torque_speed; }

void TorqueSpeedBlock::compute(const CycleState& state, BlockSlice out, CycleReport& /*report*/) {
  // M, h at the reference state
  crba(state.model, state.data, state.q);
  nonlinear_effects(state.model, state.data, state.q, state.qd);
  rows_.compute(state.data.M, state.data.h, state.qd);
  out.C() = rows_.A();
  out.lower() = rows_.lower();
  out.upper() = rows_.upper();
}

// ---- the built-in list --------------------------------------------------------------------------

ConstraintBlocks builtin_blocks(const RobotModel& model, const IKSettings& s, int frame_A, int frame_B) {
  ConstraintBlocks blocks;
  blocks.push_back(std::make_unique<BimanualBand>(model, frame_A, frame_B));  // (21)-(25), rows 0-5
  blocks.push_back(std::make_unique<TorqueSpeedBlock>(model, s));             // (34)-(35), rows 6-(5 + n)
  blocks.push_back(std::make_unique<JointLimitBlock>(model));                 // (32)-(33), bounds 0-(n − 1)
  return blocks;
}

// ---- joint limits (32)-(33) ---------------------------------------------------------------------

JointLimitBlock::JointLimitBlock(const RobotModel& model)
    : bounds_(model.q_low(), model.q_high()), qd_max_(model.qd_max()) {}

void JointLimitBlock::configure(const IKSettings& s) {
  set_damper(bounds_, s.joint_omega_n, s.joint_xi, s);
  bounds_.qdd_max = s.qdd_max;
  bounds_.margin = s.joint_limit_margin;
  // the speed at which the planned T-N curve gives no more torque
  if (s.joint_speed_limits)
    bounds_.qd_limit = planning_scale(s) * qd_max_;
  else
    bounds_.qd_limit.resize(0);
}

void JointLimitBlock::compute(const CycleState& state, BlockSlice out, CycleReport& /*report*/) {
  bounds_.compute(state.q, state.qd);
  out.lower() = bounds_.lower();
  out.upper() = bounds_.upper();
}

}  // namespace duet::ik
