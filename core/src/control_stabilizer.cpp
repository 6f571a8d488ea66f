#include <algorithm>
#include <cmath>

#include "duet/actuator.hpp"
#include "duet/control/stabilizer.hpp"
#include "duet/error.hpp"

namespace duet::control {

StabilizerGains StabilizerGains::uniform(int n, double omega) {
  return {VectorXd::Constant(n, omega * omega), VectorXd::Constant(n, 2.0 * omega)};
}

InverseDynamicsStabilizer::InverseDynamicsStabilizer(const RobotModel& model, const StabilizerGains& gains,
                                                     double tn_knee)
    : model_(model), data_(model) {
  const int n = model.nv();
  set_gains(gains);
  c_ = VectorXd::Constant(n, tn_knee);
  a_.setZero(n);
  qd_c_.setZero(n);
  tau_low_.setZero(n);
  tau_high_.setZero(n);
  saturated_joint_.setConstant(n, false);
}

void InverseDynamicsStabilizer::set_gains(const StabilizerGains& gains) {
  if (gains.Kp.size() != model_.nv() || gains.Kd.size() != model_.nv())
    throw InputError("stabilizer", "gains", "Kp and Kd need one value per QP joint");
  gains_ = gains;
  kp_over_kd_ = (gains.Kd.array() > 0.0).select(gains.Kp.array() / gains.Kd.array(), 0.0).matrix();
}

void InverseDynamicsStabilizer::compute(const Eigen::Ref<const VectorXd>& q_ref, const Eigen::Ref<const VectorXd>& qd_ref,
                                        const Eigen::Ref<const VectorXd>& qdd_ref, const Eigen::Ref<const VectorXd>& q,
                                        const Eigen::Ref<const VectorXd>& qd, Eigen::Ref<VectorXd> tau) {
  // Fig. 3(c): τ = M(q)(q̈_ref + K_p(q_ref − q) + K_d(q̇_ref − q̇)) + h(q, q̇), measured q, q̇
  a_ = qdd_ref + gains_.Kp.cwiseProduct(q_ref - q) + gains_.Kd.cwiseProduct(qd_ref - qd);
  rnea(model_, data_, q, qd, a_);
  // the passive torques the URDF states and the rigid-body model leaves out: the damping on the
  // reference speed, the dry friction on q̇_c, the speed at which the PD term vanishes (on q̇_ref a
  // joint at rest off its reference stuck there: e = F / (M K_p), 4 mrad on a forearm at ω = 30)
  qd_c_ = qd_ref + kp_over_kd_.cwiseProduct(q_ref - q);
  if (friction_compensation_)
    data_.tau += model_.damping().cwiseProduct(qd_ref) +
                 model_.friction().cwiseProduct((qd_c_.array() / kFrictionVelocity).tanh().matrix());
  // saturation by the T-N curve at the measured q̇; a NaN command becomes 0 (never sent on)
  torque_limits(model_.tau_max(), model_.qd_max(), c_, qd, tau_low_, tau_high_);
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    const double t = std::isfinite(data_.tau[i]) ? data_.tau[i] : 0.0;
    tau[i] = std::clamp(t, tau_low_[i], tau_high_[i]);
    saturated_joint_[i] = tau[i] != t;
  }
}

}  // namespace duet::control
