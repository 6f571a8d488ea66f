#pragma once
// Torque-based stabilizer (the paper's Fig. 3(c)): turns the IK's joint reference into torques from
// the measured state. Replaceable: the run loop holds a Stabilizer&.
//
//   InverseDynamicsStabilizer:
//     τ = M(q) (q̈_ref + K_p (q_ref − q) + K_d (q̇_ref − q̇)) + h(q, q̇),   q, q̇ measured,
//       + D q̇_ref + F tanh(q̇_c / v_f)       the URDF's joint damping and dry friction, fed forward
//                                            (duet's addition; off = Fig. 3(c) literally), the dry
//                                            friction on the loop's commanded speed
//                                            q̇_c = q̇_ref + (K_p / K_d)(q_ref − q)
//     saturated by the T-N curve at the measured q̇:  τ_low(q̇) ≤ τ ≤ τ_high(q̇).

#include "duet/robot_model.hpp"
#include "duet/types.hpp"

namespace duet::control {

class Stabilizer {
 public:
  virtual ~Stabilizer() = default;
  // Writes τ (n). Never throws, allocates nothing once constructed.
  virtual void compute(const Eigen::Ref<const VectorXd>& q_ref, const Eigen::Ref<const VectorXd>& qd_ref,
                       const Eigen::Ref<const VectorXd>& qdd_ref, const Eigen::Ref<const VectorXd>& q,
                       const Eigen::Ref<const VectorXd>& qd, Eigen::Ref<VectorXd> tau) = 0;
};

struct StabilizerGains {
  VectorXd Kp;  // 1/s², per joint
  VectorXd Kd;  // 1/s, per joint
  // the same gains on every joint (critically damped at natural frequency omega: Kp = ω², Kd = 2ω)
  static StabilizerGains uniform(int n, double omega);
};

class InverseDynamicsStabilizer final : public Stabilizer {
 public:
  // tau_max, qd_max from the model; knee c of the T-N curve for every joint
  InverseDynamicsStabilizer(const RobotModel& model, const StabilizerGains& gains, double tn_knee = 0.5);
  void compute(const Eigen::Ref<const VectorXd>& q_ref, const Eigen::Ref<const VectorXd>& qd_ref,
               const Eigen::Ref<const VectorXd>& qdd_ref, const Eigen::Ref<const VectorXd>& q,
               const Eigen::Ref<const VectorXd>& qd, Eigen::Ref<VectorXd> tau) override;
  void set_gains(const StabilizerGains& gains);
  // feed the model's joint damping D and dry friction F forward (docs/controller.md, "Stabilizer")
  void set_friction_compensation(bool on) { friction_compensation_ = on; }
  bool friction_compensation() const { return friction_compensation_; }
  // v_f: the speed over which the friction feed-forward turns round, smooth through q̇_c = 0
  static constexpr double kFrictionVelocity = 0.01;  // rad/s
  // q̇_c of the last compute(): the speed at which the PD term vanishes, where the dry friction is
  // fed forward (with q̇_ref alone a joint at rest off its reference stuck by F / (M K_p))
  const VectorXd& commanded_speed() const { return qd_c_; }
  const StabilizerGains& gains() const { return gains_; }
  // joint i's torque was clamped to the T-N curve in the last compute(); some joint's was
  bool saturated(Eigen::Index i) const { return saturated_joint_[i]; }
  bool saturated() const { return saturated_joint_.any(); }
  // the acceleration of the last compute(): q̈_ref + K_p(q_ref − q) + K_d(q̇_ref − q̇), Fig. 3(c)
  const VectorXd& commanded_acceleration() const { return a_; }

 private:
  const RobotModel& model_;
  RobotData data_;
  StabilizerGains gains_;
  bool friction_compensation_ = true;
  VectorXd c_, a_, tau_low_, tau_high_;
  VectorXd kp_over_kd_, qd_c_;  // K_p / K_d per joint (0 where K_d = 0), q̇_c
  Eigen::Array<bool, Eigen::Dynamic, 1> saturated_joint_;
};

}  // namespace duet::control
