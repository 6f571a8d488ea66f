#pragma once
// The spring force f of the virtual spring (23), d*_spring = d* + f ⊘ k, engaged smoothly (duet's
// addition; the paper switches f on as a step). When the commanded f changes, the f used in (23)
// moves from its value at that instant, f_0, to the new one, f_1, over T seconds. From rest:
//
//   f(τ) = f_0 + (f_1 − f_0) σ(τ / T),   σ(s) = 10s³ − 15s⁴ + 6s⁵   (min-jerk, 0 ≤ s ≤ 1)
//   ḟ(τ) = (f_1 − f_0) σ'(τ / T) / T,    σ'(s) = 30s² − 60s³ + 30s⁴
//   f̈(τ) = (f_1 − f_0) σ''(τ / T) / T²,  σ''(s) = 60s − 180s² + 120s³
//
// σ(0) = 0, σ(1) = 1, σ' and σ'' vanish at both ends: f is C² in time and so are d*_spring and the
// band (24)-(25). A retarget during a ramp starts the next one from the current f, ḟ and f̈: the
// quintic with those at s = 0 and f_1 at rest at s = 1,
//
//   f(τ) = f_0 + (f_1 − f_0) σ(s) + v_0 h₁(s) + a_0 h₂(s),   v_0 = T ḟ(0), a_0 = T² f̈(0)
//   h₁(s) = s − 6s³ + 8s⁴ − 3s⁵,   h₂(s) = ½(s² − 3s³ + 3s⁴ − s⁵)
//
// so f stays C² through the retarget too (and may pass f_0 briefly when f_1 lies behind it). From rest
// v_0 = a_0 = 0 and this is the min-jerk form above, to the bit. T = 0 is the paper's step: f = f_1
// at once. No allocation.

#include "duet/min_jerk.hpp"
#include "duet/types.hpp"

namespace duet::ik {

// σ, σ', σ'' above: duet::min_jerk_blend, _rate, _accel (duet/min_jerk.hpp)
using duet::min_jerk_blend;
using duet::min_jerk_blend_rate;
using duet::min_jerk_blend_accel;

class SpringRamp {
 public:
  // T in seconds, >= 0 and finite (InputError otherwise)
  void set_duration(double T);
  double duration() const { return T_; }

  // f = f_1 = `f` at once, no ramp
  void reset(const Vector6d& f);
  // a new commanded force: from the current f to `f` over T (at once when T = 0); a no-op when
  // `f` already is the target
  void retarget(const Vector6d& f);
  // the ramp's clock moves on by dt (one control cycle)
  void advance(double dt);

  const Vector6d& value() const { return f_; }     // f used in (23), N and N·m
  const Vector6d& rate() const { return f_dot_; }  // ḟ, N/s and N·m/s
  const Vector6d& accel() const { return f_ddot_; }  // f̈, N/s² and N·m/s²
  const Vector6d& target() const { return f_1_; }
  bool ramping() const { return tau_ < T_; }

 private:
  void evaluate();

  double T_ = 0.0, tau_ = 0.0;  // duration, time since the ramp began
  Vector6d f_0_ = Vector6d::Zero(), f_1_ = Vector6d::Zero();
  Vector6d v_0_ = Vector6d::Zero(), a_0_ = Vector6d::Zero();  // T ḟ and T² f̈ at the retarget
  Vector6d f_ = Vector6d::Zero(), f_dot_ = Vector6d::Zero(), f_ddot_ = Vector6d::Zero();
};

}  // namespace duet::ik
