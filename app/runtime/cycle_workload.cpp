#include <cmath>
#include <numbers>

#include "cycle_workload.hpp"
#include "duet/so3.hpp"

namespace duet::app {

CycleWorkload::CycleWorkload(const RobotModel& model, const Eigen::Ref<const VectorXd>& q_home,
                             const ik::IKSettings& settings, double duration, ik::ConstraintBlocks blocks)
    : ik_(model, settings, std::move(blocks)), stabilizer_(model, control::StabilizerGains::uniform(model.nv(), 60.0), settings.tn_knee),
      q_home_(q_home), q_meas_(q_home), qd_meas_(VectorXd::Zero(model.nv())), tau_(VectorXd::Zero(model.nv())) {
  ik_.reset(q_home_);
  const Isometry3d X_c = ik_.X_ref_primary();
  // Table I sine at 0.05 Hz, amplitudes ramped in over 2 s (minimum jerk)
  const double pi = std::numbers::pi, w = 2.0 * pi * 0.05, a_p = 0.35, a_o = 10.0 * pi / 180.0;
  const Vector3d phase(0.0, pi / 8, pi / 4);
  const int n = static_cast<int>(duration / settings.dt);
  targets_.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = k * settings.dt, tau = std::min(t / 2.0, 1.0);
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    const double s_dot = t < 2.0 ? 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / 2.0 : 0.0;
    Vector3d sn, cs;
    for (int i = 0; i < 3; ++i) {
      sn[i] = std::sin(w * t + phase[i]);
      cs[i] = std::cos(w * t + phase[i]);
    }
    const Vector3d shape = s * sn, shape_dot = s_dot * sn + s * w * cs;
    ik::HandTargets& h = targets_[static_cast<size_t>(k)];
    h.X_des_primary.translation() = X_c.translation() + a_p * shape;
    h.X_des_primary.linear() = so3::exp(a_o * shape) * X_c.linear();
    h.V_des_primary.head<3>() = a_p * shape_dot;
    h.V_des_primary.tail<3>() = so3::left_jacobian(a_o * shape) * (a_o * shape_dot);
  }
}

void CycleWorkload::restart() { ik_.reset(q_home_); }

const ik::CycleReport& CycleWorkload::cycle(int k) {
  const ik::CycleReport& r = ik_.step(targets_[static_cast<size_t>(k)]);
  // perfect tracking, measured with a fixed 1 mrad offset so that the stabilizer's feedback works
  q_meas_ = ik_.q_ref().array() + 1e-3;
  qd_meas_ = ik_.qd_ref();
  stabilizer_.compute(ik_.q_ref(), ik_.qd_ref(), ik_.qdd_ref(), q_meas_, qd_meas_, tau_);
  return r;
}

}  // namespace duet::app
