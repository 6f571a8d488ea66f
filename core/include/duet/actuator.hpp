#pragma once
// The actuator's torque–speed (T-N) curve of SPEC §1, shared by the plant (which applies it to every
// torque command) and by the controller's T-N constraint (34)-(35):
//
//   τ_high(q̇) = τ_max                                   for q̇ ≤ c·q̇_max
//             = τ_max (q̇_max − q̇) / ((1 − c) q̇_max)     for c·q̇_max < q̇ < q̇_max
//             = 0                                       for q̇ ≥ q̇_max
//   τ_low(q̇)  = −τ_high(−q̇)
//
// c = 0.5 unless a joint says otherwise.

#include <algorithm>

#include "duet/types.hpp"

namespace duet {

struct TorqueSpeedCurve {
  double tau_max = 0.0;  // N·m (URDF effort)
  double qd_max = 0.0;   // rad/s (URDF velocity)
  double c = 0.5;        // knee of the curve, as a fraction of qd_max

  double tau_high(double qd) const {
    const double knee = c * qd_max;
    if (qd <= knee) return tau_max;
    if (qd >= qd_max) return 0.0;
    return tau_max * (qd_max - qd) / (qd_max - knee);
  }
  double tau_low(double qd) const { return -tau_high(-qd); }
  // the command the actuator can deliver at speed qd
  double saturate(double tau, double qd) const { return std::clamp(tau, tau_low(qd), tau_high(qd)); }
};

// Element-wise limits for a set of joints: tau_low/tau_high at velocities qd. No allocation when the
// outputs already have the size of qd.
inline void torque_limits(const Eigen::Ref<const VectorXd>& tau_max, const Eigen::Ref<const VectorXd>& qd_max,
                          const Eigen::Ref<const VectorXd>& c, const Eigen::Ref<const VectorXd>& qd,
                          Eigen::Ref<VectorXd> tau_low, Eigen::Ref<VectorXd> tau_high) {
  for (Eigen::Index i = 0; i < qd.size(); ++i) {
    const TorqueSpeedCurve curve{tau_max[i], qd_max[i], c[i]};
    tau_low[i] = curve.tau_low(qd[i]);
    tau_high[i] = curve.tau_high(qd[i]);
  }
}

}  // namespace duet
