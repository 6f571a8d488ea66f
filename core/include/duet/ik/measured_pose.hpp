#pragma once
// The relative pose and band margin of two measured hand poses (a plant's, a log's), as the
// controller defines them on its reference (RelativePoseKinematics::d(), BimanualIK::margin()):
//
//   d   = [R_Aᵀ (p_B − p_A); log(R*ᵀ R_Aᵀ R_B)]                  (9), d_o against R*
//   margin = min(d − d_low, d_high − d), per component, negative outside the band (21)-(22)
//
// Pure functions of poses: no robot model, no allocation.

#include <algorithm>

#include "duet/so3.hpp"
#include "duet/types.hpp"

namespace duet::ik {

// relative pose of B in A against R*, from the two hands' poses in one frame (9)
inline Vector6d relative_pose(const Isometry3d& X_A, const Isometry3d& X_B, const Matrix3d& R_star) {
  Vector6d d;
  d.head<3>() = X_A.linear().transpose() * (X_B.translation() - X_A.translation());
  d.tail<3>() = so3::log(R_star.transpose() * X_A.linear().transpose() * X_B.linear());
  return d;
}

// distance of d inside the band [d_low, d_high], per component (negative: outside)
inline Vector6d band_margin(const Vector6d& d, const Vector6d& d_low, const Vector6d& d_high) {
  return (d - d_low).cwiseMin(d_high - d);
}

}  // namespace duet::ik
