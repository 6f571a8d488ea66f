#pragma once
// The row builders of the IK's constraints (paper Section II-B, IV-B). Each is a small class that
// owns its rows in preallocated storage; compute() fills them and they are read back by const
// reference (TSID-like): `lower ≤ A x ≤ upper` for row blocks, `lower ≤ x ≤ upper` for the simple
// bounds. blocks.hpp writes them into the IK's qp::Problem. Nothing here allocates after
// construction.
//
//   second-order damper (5)-(6) on a scalar x with bounds [x_low, x_high]:
//     ω_n²(x_low − x) − 2ξω_n ẋ ≤ ẍ ≤ ω_n²(x_high − x) − 2ξω_n ẋ
//   one-step look-ahead (duet's discrete-time row, docs/controller.md): with q̈ held over Δt,
//     x_low ≤ x + ẋΔt + ½ẍΔt² ≤ x_high   ⇔   2(x_low − x − ẋΔt)/Δt² ≤ ẍ ≤ 2(x_high − x − ẋΔt)/Δt²
//   and the invariant-set look-ahead (the next state stays where the damper alone keeps x in band)
//   joint limits (32)-(33): the damper on q, as the QP's simple bounds on q̈
//   T-N (34)-(35): τ_low(q̇) − h ≤ M q̈ ≤ τ_high(q̇) − h   (h dropped when include_h is false)
//   bimanual (21)-(22): d_low − … ≤ G(X − Y) q̈ ≤ d_high − …, damper on d minus the drift, with the
//     virtual spring (23)-(25): d_low/high = d*_spring ∓ Δd, d*_spring = d* + f ⊘ k.
//   velocity box (`velocity_box`, docs/comparison.md): −λ(d − d_low) ≤ ḋ ≤ λ(d_high − d) on the
//     velocity one control step ahead, ḋ⁺ = ḋ + d̈Δt, d̈ = G(X − Y) q̈ + drift.

#include <limits>

#include "duet/ik/relative_pose.hpp"
#include "duet/types.hpp"

namespace duet::ik {

// ---- the second-order damper (5)-(6), the general building block -------------------------------

struct DamperBounds {
  double lower, upper;  // on ẍ
};
// (5)-(6): bounds on ẍ that keep x in [x_low, x_high] without overshoot for ξ ≥ 1.
inline DamperBounds damper_bounds(double x, double xd, double x_low, double x_high, double omega_n, double xi) {
  const double w2 = omega_n * omega_n, c = 2.0 * xi * omega_n;
  return {w2 * (x_low - x) - c * xd, w2 * (x_high - x) - c * xd};
}
// the one-step look-ahead: bounds on a constant ẍ over Δt that keep x(t + Δt) in [x_low, x_high]
inline DamperBounds lookahead_bounds(double x, double xd, double x_low, double x_high, double dt) {
  const double s = 2.0 / (dt * dt);
  return {s * (x_low - x - xd * dt), s * (x_high - x - xd * dt)};
}
// The invariant-set look-ahead: bounds on a constant ẍ over Δt that keep the next state inside the
// damper's invariant set (below): with x⁺ = x + ẋΔt + ½ẍΔt², ẋ⁺ = ẋ + ẍΔt,
//   ẋ⁺ ≤ λ(x_high − x⁺)  ⇔  ẍ ≤ [λ(x_high − x − ẋΔt) − ẋ] / (Δt(1 + ½λΔt)),   and the mirror for x_low.
// Inside the set it is looser than the damper (test InvariantSetRowNeverBindsInsideTheSet); it pulls
// the state back when prediction errors of the nonlinear d(q) have pushed it out.
inline DamperBounds invariant_set_bounds(double x, double xd, double x_low, double x_high, double lambda, double dt) {
  const double s = 1.0 / (dt * (1.0 + 0.5 * lambda * dt));
  return {(-lambda * (x - x_low + xd * dt) - xd) * s, (lambda * (x_high - x - xd * dt) - xd) * s};
}
// The velocities from which the damper keeps x in the band forever (its invariant set):
// −λ (x − x_low) ≤ ẋ ≤ λ (x_high − x), λ = ω_n (ξ − √(ξ² − 1)) the slow root of s² + 2ξω_n s + ω_n².
// Inside it the damper alone never lets x leave the band, in continuous time and under a zero-order
// hold of ẍ with ω_n Δt < 1 (proof in docs/controller.md, test DamperKeepsDoubleIntegratorInBand).
double damper_slow_root(double omega_n, double xi);
inline DamperBounds damper_admissible_velocity(double x, double x_low, double x_high, double omega_n, double xi) {
  const double lambda = damper_slow_root(omega_n, xi);
  return {-lambda * (x - x_low), lambda * (x_high - x)};
}

// The damper's interval intersected with the position and the invariant-set look-aheads when the
// three meet; else with the position look-ahead alone; else the damper alone (`conflict` is set
// when the three do not meet: the state is outside the damper's invariant set, and the damper
// recovers smoothly). x_high = ∞ (or x_low = −∞) gives the one-sided rows.
DamperBounds damper_with_lookahead(double x, double xd, double x_low, double x_high, double omega_n, double xi,
                                   bool lookahead, double dt, bool& conflict);

// ---- joint limits (32)-(33) ---------------------------------------------------------------------

class JointLimitBounds {
 public:
  JointLimitBounds(const VectorXd& q_low, const VectorXd& q_high);
  double omega_n = 20.0, xi = 1.0;
  bool lookahead = true;  // also keep q(t + Δt) inside (with q̈ held)
  double dt = 1e-3;
  // |q̈| ≤ qdd_max (duet's addition, docs/controller.md), intersected with the damper's interval;
  // where they do not meet the damper wins (the position limits are hard)
  double qdd_max = std::numeric_limits<double>::infinity();
  // rad, >= 0: the damper keeps q within [q_low + margin, q_high − margin] (duet's addition): room
  // for the plant's tracking error inside the actuator's hard limit
  double margin = 0.0;
  // the speed limit of the T-N curve as a bound on the next sample (duet's addition,
  // docs/controller.md "Joint speed"): |q̇ + q̈Δt| ≤ qd_limit, per joint; empty = off. Like the cap
  // it yields to the position damper where the two do not meet
  VectorXd qd_limit;
  void compute(const Eigen::Ref<const VectorXd>& q, const Eigen::Ref<const VectorXd>& qd);
  const VectorXd& lower() const { return lower_; }
  const VectorXd& upper() const { return upper_; }

 private:
  VectorXd q_low_, q_high_, lower_, upper_;
};

// ---- T-N (34)-(35) ------------------------------------------------------------------------------

class TorqueSpeedRows {
 public:
  // per-joint T-N curve: tau_max (effort), qd_max (velocity), c (knee fraction)
  TorqueSpeedRows(const VectorXd& tau_max, const VectorXd& qd_max, const VectorXd& c);
  bool include_h = true;  // false: the paper's literal τ_low ≤ I q̈ ≤ τ_high
  // M, h at (q, q̇) (after crba / nonlinear_effects), the curve at q̇
  void compute(const Eigen::Ref<const MatrixXd>& M, const Eigen::Ref<const VectorXd>& h,
               const Eigen::Ref<const VectorXd>& qd);
  const MatrixXd& A() const { return A_; }
  const VectorXd& lower() const { return lower_; }
  const VectorXd& upper() const { return upper_; }
  const VectorXd& tau_low() const { return tau_low_; }
  const VectorXd& tau_high() const { return tau_high_; }

 private:
  VectorXd tau_max_, qd_max_, c_;
  MatrixXd A_;
  VectorXd lower_, upper_, tau_low_, tau_high_;
};

// ---- bimanual (21)-(25) -------------------------------------------------------------------------

class BimanualRows {
 public:
  explicit BimanualRows(int nv);
  double omega_n = 20.0, xi = 1.0;                 // Table II
  Vector6d delta_d = Vector6d::Zero();             // Δd, per axis (3)-(4)
  Vector6d d_star = Vector6d::Zero();              // d* (its orientation part is 0: R* is in d_o)
  Vector6d spring_f = Vector6d::Zero();            // f (23)
  Vector6d spring_k = Vector6d::Constant(1.0);     // k (23)
  // ḟ, f̈ while f ramps (SpringRamp): the band moves with ċ = ḟ ⊘ k, c̈ = f̈ ⊘ k and the damper acts
  // on the distance to the moving bound (duet; zero = the paper's fixed band)
  Vector6d spring_f_dot = Vector6d::Zero(), spring_f_ddot = Vector6d::Zero();
  // discrete time (docs/controller.md): the look-ahead row on the same matrix and a tiny margin
  // by which both the damper and the look-ahead see the band shrunk
  bool lookahead = true;
  double dt = 1e-3;
  Vector6d margin = Vector6d::Constant(1e-5);  // [NUMERIC] m, rad: covers the O(Δt³) kinematic nonlinearity

  // d*_spring = d* + f ⊘ k (23); the band (24)-(25)
  Vector6d d_star_spring() const;
  Vector6d d_low() const { return d_star_spring() - delta_d; }
  Vector6d d_high() const { return d_star_spring() + delta_d; }

  // rows from the relative pose kinematics at the current state
  void compute(const RelativePoseKinematics& rel);
  const Matrix6Xd& A() const { return A_; }
  const Vector6d& lower() const { return lower_; }
  const Vector6d& upper() const { return upper_; }
  // per axis: true where the look-ahead interval did not meet the damper's (the state was already
  // outside the damper's invariant set) and the damper alone was used
  int lookahead_conflicts() const { return conflicts_; }

 private:
  Matrix6Xd A_;
  Vector6d lower_, upper_;
  int conflicts_ = 0;
};

// ---- the velocity box of velocity-level IK (Faverjon & Tournassoud's velocity damper) ----------

// The relative pose as a first-order box, ḋ ∈ [−λ(d − d_low), λ(d_high − d)], imposed on the
// velocity the reference reaches after one step with q̈ held, ḋ⁺ = ḋ + (G(X − Y) q̈ + drift)Δt:
//   (−λ(d − d_low) − ḋ)/Δt − drift ≤ G(X − Y) q̈ ≤ (λ(d_high − d) − ḋ)/Δt − drift
// (a velocity-level QP IK at 1 kHz solves for q̇⁺ under the same box). No damper on ḋ, no look-ahead
// on d and no margin: the box as such libraries state it.
class VelocityBoxRows {
 public:
  explicit VelocityBoxRows(int nv);
  double lambda = 20.0;  // 1/s
  double dt = 1e-3;
  void compute(const RelativePoseKinematics& rel, const Vector6d& d_low, const Vector6d& d_high);
  const Matrix6Xd& A() const { return A_; }
  const Vector6d& lower() const { return lower_; }
  const Vector6d& upper() const { return upper_; }

 private:
  Matrix6Xd A_;
  Vector6d lower_, upper_;
};

}  // namespace duet::ik
