#include <algorithm>
#include <cmath>

#include "duet/actuator.hpp"
#include "duet/ik/constraints.hpp"

namespace duet::ik {

double damper_slow_root(double omega_n, double xi) {
  // roots of s² + 2ξω_n s + ω_n² are −ω_n(ξ ∓ √(ξ² − 1)); for ξ < 1 (oscillatory, not invariant)
  // the real part ξω_n is returned
  if (xi <= 1.0) return xi * omega_n;
  return omega_n * (xi - std::sqrt(xi * xi - 1.0));
}

DamperBounds damper_with_lookahead(double x, double xd, double x_low, double x_high, double omega_n, double xi,
                                   bool lookahead, double dt, bool& conflict) {
  DamperBounds b = damper_bounds(x, xd, x_low, x_high, omega_n, xi);
  conflict = false;
  if (!lookahead) return b;
  // the damper ∩ the position look-ahead ∩ the invariant-set look-ahead; when the three do not meet,
  // the first two; when those do not, the damper alone
  const DamperBounds la = lookahead_bounds(x, xd, x_low, x_high, dt);
  const DamperBounds inv = invariant_set_bounds(x, xd, x_low, x_high, damper_slow_root(omega_n, xi), dt);
  const double lower = std::max(b.lower, la.lower), upper = std::min(b.upper, la.upper);
  const double lower3 = std::max(lower, inv.lower), upper3 = std::min(upper, inv.upper);
  if (lower3 <= upper3) return {lower3, upper3};
  conflict = true;
  if (lower <= upper) return {lower, upper};
  return b;
}

// ---- joint limits (32)-(33) ---------------------------------------------------------------------

JointLimitBounds::JointLimitBounds(const VectorXd& q_low, const VectorXd& q_high)
    : q_low_(q_low), q_high_(q_high), lower_(VectorXd::Zero(q_low.size())), upper_(VectorXd::Zero(q_low.size())) {}

void JointLimitBounds::compute(const Eigen::Ref<const VectorXd>& q, const Eigen::Ref<const VectorXd>& qd) {
  // (32)-(33): ω_n²(q_low − q) − 2ξω_n q̇ ≤ q̈ ≤ ω_n²(q_high − q) − 2ξω_n q̇, per joint
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    bool conflict = false;
    const DamperBounds b =
        damper_with_lookahead(q[i], qd[i], q_low_[i] + margin, q_high_[i] - margin, omega_n, xi, lookahead, dt, conflict);
    double lower = std::max(b.lower, -qdd_max), upper = std::min(b.upper, qdd_max);
    if (qd_limit.size() > 0) {  // |q̇ + q̈Δt| ≤ q̇_limit
      lower = std::max(lower, (-qd_limit[i] - qd[i]) / dt);
      upper = std::min(upper, (qd_limit[i] - qd[i]) / dt);
    }
    lower_[i] = lower <= upper ? lower : b.lower;
    upper_[i] = lower <= upper ? upper : b.upper;
  }
}

// ---- T-N (34)-(35) ------------------------------------------------------------------------------

TorqueSpeedRows::TorqueSpeedRows(const VectorXd& tau_max, const VectorXd& qd_max, const VectorXd& c)
    : tau_max_(tau_max), qd_max_(qd_max), c_(c) {
  const Eigen::Index n = tau_max.size();
  A_.setZero(n, n);
  for (VectorXd* v : {&lower_, &upper_, &tau_low_, &tau_high_}) v->setZero(n);
}

void TorqueSpeedRows::compute(const Eigen::Ref<const MatrixXd>& M, const Eigen::Ref<const VectorXd>& h,
                              const Eigen::Ref<const VectorXd>& qd) {
  // (34)-(35): τ_low(q̇) − h ≤ M q̈ ≤ τ_high(q̇) − h
  torque_limits(tau_max_, qd_max_, c_, qd, tau_low_, tau_high_);
  A_ = M;
  if (include_h) {
    lower_ = tau_low_ - h;
    upper_ = tau_high_ - h;
  } else {
    lower_ = tau_low_;
    upper_ = tau_high_;
  }
}

// ---- bimanual (21)-(25) -------------------------------------------------------------------------

BimanualRows::BimanualRows(int nv) {
  A_.setZero(6, nv);
  lower_.setZero();
  upper_.setZero();
}

Vector6d BimanualRows::d_star_spring() const {
  // (23): d*_spring = d* + f ⊘ k
  return d_star + spring_f.cwiseQuotient(spring_k);
}

void BimanualRows::compute(const RelativePoseKinematics& rel) {
  // (24)-(25), the band shrunk by the margin for the discrete-time guarantee
  const Vector6d center = d_star_spring();
  const Vector6d low = center - delta_d + margin, high = center + delta_d - margin;
  const Vector6d& d = rel.d();
  const Vector6d& d_dot = rel.d_dot();
  const Vector6d& drift = rel.drift();
  // a moving band (f ramping, (23)): the damper on e = d − d_low(t), ë ≥ −ω_n²e − 2ξω_n ė, i.e. on
  // d̈ − c̈ with the relative rate ḋ − ċ; both zero for a fixed band
  const Vector6d c_dot = spring_f_dot.cwiseQuotient(spring_k), c_ddot = spring_f_ddot.cwiseQuotient(spring_k);
  // (21)-(22): damper (5)-(6) on d minus the drift, on the rows G(X − Y)
  A_ = rel.rows();
  conflicts_ = 0;
  for (int i = 0; i < 6; ++i) {
    bool conflict = false;
    const DamperBounds b =
        damper_with_lookahead(d[i], d_dot[i] - c_dot[i], low[i], high[i], omega_n, xi, lookahead, dt, conflict);
    conflicts_ += conflict ? 1 : 0;
    lower_[i] = b.lower + c_ddot[i] - drift[i];
    upper_[i] = b.upper + c_ddot[i] - drift[i];
  }
}

// ---- velocity box -------------------------------------------------------------------------------

VelocityBoxRows::VelocityBoxRows(int nv) {
  A_.setZero(6, nv);
  lower_.setZero();
  upper_.setZero();
}

void VelocityBoxRows::compute(const RelativePoseKinematics& rel, const Vector6d& d_low, const Vector6d& d_high) {
  // −λ(d − d_low) ≤ ḋ + d̈Δt ≤ λ(d_high − d),  d̈ = G(X − Y) q̈ + drift
  const Vector6d& d = rel.d();
  const Vector6d& d_dot = rel.d_dot();
  A_ = rel.rows();
  lower_ = (-lambda * (d - d_low) - d_dot) / dt - rel.drift();
  upper_ = (lambda * (d_high - d) - d_dot) / dt - rel.drift();
}

}  // namespace duet::ik
