#pragma once
// The min-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1] (clamped outside) and its derivatives
// with respect to τ: s(0) = 0, s(1) = 1, s' and s'' vanish at both ends. Used by the min_jerk pose
// generator (pose_generator.hpp) and the spring ramp (ik/spring_ramp.hpp).

#include <algorithm>

namespace duet {

inline double min_jerk_blend(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

// s'(τ) = 30τ²(1 − τ)²
inline double min_jerk_blend_rate(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
}

// s''(τ) = 60τ − 180τ² + 120τ³
inline double min_jerk_blend_accel(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return 60.0 * tau * (1.0 + tau * (-3.0 + 2.0 * tau));
}

}  // namespace duet
