#include <algorithm>
#include <cmath>

#include "duet/error.hpp"
#include "duet/ik/spring_ramp.hpp"

namespace duet::ik {

void SpringRamp::set_duration(double T) {
  if (!(T >= 0.0) || !std::isfinite(T)) throw InputError("ik settings", "spring_ramp", "must be >= 0 and finite");
  T_ = T;
  evaluate();
}

void SpringRamp::reset(const Vector6d& f) {
  f_0_ = f_1_ = f;
  tau_ = T_;
  evaluate();
}

void SpringRamp::retarget(const Vector6d& f) {
  if (f == f_1_) return;
  f_0_ = f_;  // from where f is now, also during a ramp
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
  // (23)'s f along the min-jerk blend; at the end (and for T = 0) exactly f_1
  if (!ramping()) {
    f_ = f_1_;
    f_dot_.setZero();
    f_ddot_.setZero();
    return;
  }
  const double s = tau_ / T_;
  f_ = f_0_ + (f_1_ - f_0_) * min_jerk_blend(s);
  f_dot_ = (f_1_ - f_0_) * (min_jerk_blend_rate(s) / T_);
  f_ddot_ = (f_1_ - f_0_) * (min_jerk_blend_accel(s) / (T_ * T_));
}

}  // namespace duet::ik
