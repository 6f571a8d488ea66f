#pragma once
// SO(3) helpers on rotation vectors φ = θ u (SPEC §2: orientation errors are rotation vectors, never
// Euler-angle differences).
//
//   exp(φ) = I + sinθ/θ [φ]× + (1 − cosθ)/θ² [φ]×²                      (Rodrigues)
//   log(R) = φ with exp(φ) = R, θ ∈ [0, π]
//   J_l(φ) = I + (1 − cosθ)/θ² [φ]× + (θ − sinθ)/θ³ [φ]×²               left Jacobian:
//            d/dt exp(φ) = [J_l(φ) φ̇]× exp(φ)
//   J_l⁻¹(φ) = I − ½[φ]× + (1/θ² − (1 + cosθ)/(2θ sinθ)) [φ]×²
//
// Small-angle branches use the Taylor series to second order: [NUMERIC] below θ = 1e-4 the series
// error is below 1e-17.

#include <cmath>

#include "duet/types.hpp"

namespace duet::so3 {

inline Matrix3d hat(const Vector3d& w) {
  Matrix3d S;
  S << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return S;
}

inline Matrix3d exp(const Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Matrix3d S = hat(phi);
  double a, b;  // sinθ/θ, (1 − cosθ)/θ²
  if (t2 < 1e-8) {
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
  } else {
    const double t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  return Matrix3d::Identity() + a * S + b * S * S;
}

inline Vector3d log(const Matrix3d& R) {
  // angle-axis through Eigen's quaternion path, which is accurate near 0 and π
  const Eigen::AngleAxisd aa(R);
  double angle = aa.angle();
  Vector3d axis = aa.axis();
  if (angle > M_PI) {
    angle = 2.0 * M_PI - angle;
    axis = -axis;
  }
  return angle * axis;
}

inline Matrix3d left_jacobian(const Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Matrix3d S = hat(phi);
  double a, b;  // (1 − cosθ)/θ², (θ − sinθ)/θ³
  if (t2 < 1e-8) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Matrix3d::Identity() + a * S + b * S * S;
}

inline Matrix3d left_jacobian_inverse(const Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Matrix3d S = hat(phi);
  double c;  // 1/θ² − (1 + cosθ)/(2θ sinθ)
  if (t2 < 1e-8) {
    c = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    c = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  return Matrix3d::Identity() - 0.5 * S + c * S * S;
}

}  // namespace duet::so3
