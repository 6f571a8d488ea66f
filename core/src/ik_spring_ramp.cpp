#include <algorithm>
#include <cmath>

#include "duet/error.hpp"
#include "duet/ik/spring_ramp.hpp"

namespace duet::ik {
namespace {

// The quintic Hermite functions for a start with a rate and an acceleration, on s ∈ [0, 1]:
// h1(0) = 0, h1'(0) = 1, h2(0) = h2'(0) = 0, h2''(0) = 1, every other value and first and second
// derivative zero at both ends (h1'' at 0 too); with σ (min_jerk_blend) they span the quintics
// with p(1) = f_1, p'(1) = p''(1) = 0.
struct Hermite {
  double h, rate, accel;
};
Hermite h1(double s) {
  return {s * (1.0 + s * s * (-6.0 + s * (8.0 - 3.0 * s))), 1.0 + s * s * (-18.0 + s * (32.0 - 15.0 * s)),
          s * (-36.0 + s * (96.0 - 60.0 * s))};
}
Hermite h2(double s) {
  return {0.5 * s * s * (1.0 + s * (-3.0 + s * (3.0 - s))), s * (1.0 + s * (-4.5 + s * (6.0 - 2.5 * s))),
          1.0 + s * (-9.0 + s * (18.0 - 10.0 * s))};
}

}  // namespace

void SpringRamp::set_duration(double T) {
  if (!(T >= 0.0) || !std::isfinite(T)) throw InputError("ik settings", "spring_ramp", "must be >= 0 and finite");
  T_ = T;
  evaluate();
}

void SpringRamp::reset(const Vector6d& f) {
  f_0_ = f_1_ = f;
  v_0_.setZero();
  a_0_.setZero();
  tau_ = T_;
  evaluate();
}

void SpringRamp::retarget(const Vector6d& f) {
  if (f == f_1_) return;
  // from where f is now, with its rate and acceleration (zero at rest; during a ramp, those of the
  // ramp so far), in units of the new ramp's normalised time s = τ / T
  f_0_ = f_;
  v_0_ = f_dot_ * T_;
  a_0_ = f_ddot_ * (T_ * T_);
  f_1_ = f;
  tau_ = 0.0;
  evaluate();
}

void SpringRamp::advance(double dt) {
  if (!ramping()) return;
  tau_ = std::min(tau_ + dt, T_);
  evaluate();
}

void SpringRamp::evaluate() {
  // (23)'s f along the quintic from (f_0, v_0, a_0) to f_1 at rest; at the end (and for T = 0)
  // exactly f_1
  if (!ramping()) {
    f_ = f_1_;
    f_dot_.setZero();
    f_ddot_.setZero();
    return;
  }
  const double s = tau_ / T_;
  const Hermite b = h1(s), c = h2(s);
  f_ = f_0_ + (f_1_ - f_0_) * min_jerk_blend(s) + v_0_ * b.h + a_0_ * c.h;
  f_dot_ = (f_1_ - f_0_) * (min_jerk_blend_rate(s) / T_) + (v_0_ * b.rate + a_0_ * c.rate) / T_;
  f_ddot_ = (f_1_ - f_0_) * (min_jerk_blend_accel(s) / (T_ * T_)) + (v_0_ * b.accel + a_0_ * c.accel) / (T_ * T_);
}

}  // namespace duet::ik
