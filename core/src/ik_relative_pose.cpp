#include <algorithm>
#include <cmath>

#include "duet/ik/relative_pose.hpp"
#include "duet/so3.hpp"

namespace duet::ik {

Matrix3d left_jacobian_inverse_derivative(const Vector3d& phi, const Vector3d& phi_dot) {
  // J_l⁻¹(φ) = I − ½[φ]× + c(θ)[φ]×²  ⇒  d/dt = −½[φ̇]× + ċ [φ]×² + c ([φ̇]×[φ]× + [φ]×[φ̇]×),
  // ċ = c'(θ) θ̇ = (c'(θ)/θ) φᵀφ̇
  const double t2 = phi.squaredNorm();
  const Matrix3d S = so3::hat(phi), Sd = so3::hat(phi_dot);
  double c, e;  // c(θ) and c'(θ)/θ
  if (t2 < 0.25) {
    // [NUMERIC] series below θ = 0.5 (from cot x = 1/x − x/3 − x³/45 − 2x⁵/945 − x⁷/4725 − 2x⁹/93555);
    // the closed form cancels badly at small θ
    c = 1.0 / 12 + t2 * (1.0 / 720 + t2 * (1.0 / 30240 + t2 * (1.0 / 1209600 + t2 / 47900160)));
    e = 1.0 / 360 + t2 * (1.0 / 7560 + t2 * (1.0 / 201600 + t2 / 5987520));
  } else {
    const double t = std::sqrt(t2);
    const double cot = 1.0 / std::tan(0.5 * t), s = std::sin(0.5 * t);
    c = 1.0 / t2 - cot / (2.0 * t);
    e = (-2.0 / (t2 * t) + cot / (2.0 * t2) + 1.0 / (4.0 * t * s * s)) / t;
  }
  return -0.5 * Sd + (e * phi.dot(phi_dot)) * S * S + c * (Sd * S + S * Sd);
}

RelativePoseKinematics::RelativePoseKinematics(const RobotModel& model, int frame_A, int frame_B)
    : frame_A_(frame_A), frame_B_(frame_B) {
  const int n = model.nv();
  for (Matrix6Xd* M : {&J_A_, &J_B_, &X_, &Y_, &XmY_, &rows_}) M->setZero(6, n);
  for (Vector6d* v : {&V_WA_, &V_WB_, &bias_A_, &bias_B_, &d_, &d_dot_, &rel_vel_, &rel_drift_, &drift_}) v->setZero();
  G_o_.setIdentity();
}

void RelativePoseKinematics::compute(const RobotModel& model, const RobotData& data,
                                     const Eigen::Ref<const VectorXd>& qd) {
  // hands: poses, velocities, Jacobians, classical biases J̇q̇
  X_WA_ = frame_pose(model, data, frame_A_);
  X_WB_ = frame_pose(model, data, frame_B_);
  V_WA_ = frame_velocity(model, data, frame_A_);
  V_WB_ = frame_velocity(model, data, frame_B_);
  frame_jacobian(model, data, frame_A_, J_A_);
  frame_jacobian(model, data, frame_B_, J_B_);
  bias_A_ = frame_acceleration_bias(model, data, frame_A_);
  bias_B_ = frame_acceleration_bias(model, data, frame_B_);

  const Matrix3d R_A = X_WA_.linear();
  const Vector3d r = X_WB_.translation() - X_WA_.translation();  // p_B − p_A in W

  // (17): X = diag(R_Aᵀ, R_Aᵀ) [−J_A J_B]; with one shared q this is diag(R_Aᵀ, R_Aᵀ)(J_B − J_A)
  // (two products each: a product of a difference would evaluate it into a heap temporary)
  X_.topRows<3>().noalias() = R_A.transpose() * J_B_.topRows<3>();
  X_.topRows<3>().noalias() -= R_A.transpose() * J_A_.topRows<3>();
  X_.bottomRows<3>().noalias() = R_A.transpose() * J_B_.bottomRows<3>();
  X_.bottomRows<3>().noalias() -= R_A.transpose() * J_A_.bottomRows<3>();
  // (18): Y = [rows ((p_B − p_A) ×_i r_A,i)ᵀ; 0] ʷJ_A,0, r_A,i the columns of R_A (12)-(15)
  Matrix3d P;
  for (int i = 0; i < 3; ++i) P.row(i) = r.cross(R_A.col(i)).transpose();
  Y_.topRows<3>().noalias() = P * J_A_.bottomRows<3>();
  Y_.bottomRows<3>().setZero();
  XmY_ = X_ - Y_;
  // (19)
  rel_vel_.noalias() = XmY_ * qd;

  // (9) and d_o = log(R*ᵀ R_Aᵀ R_B)
  d_.head<3>().noalias() = R_A.transpose() * r;
  const Matrix3d R_AB = R_A.transpose() * X_WB_.linear();
  d_.tail<3>() = so3::log(R_star_.transpose() * R_AB);

  // ḋ (exact map, (10) with J_l⁻¹): ḋ_p = ᴬv_B, ḋ_o = J_l⁻¹(d_o) R*ᵀ ᴬω_B
  const Matrix3d Jinv = so3::left_jacobian_inverse(d_.tail<3>());
  const Matrix3d G_exact = Jinv * R_star_.transpose();
  d_dot_.head<3>() = rel_vel_.head<3>();
  d_dot_.tail<3>().noalias() = G_exact * rel_vel_.tail<3>();

  // (Ẋ − Ẏ) q̇: relative acceleration at q̈ = 0 from the classical biases [a; α]
  const Vector3d w_A = V_WA_.tail<3>(), w_B = V_WB_.tail<3>();
  const Vector3d r_dot = V_WB_.head<3>() - V_WA_.head<3>();
  const Vector3d a_A = bias_A_.head<3>(), a_B = bias_B_.head<3>();
  const Vector3d al_A = bias_A_.tail<3>(), al_B = bias_B_.tail<3>();
  rel_drift_.head<3>().noalias() =
      R_A.transpose() * (a_B - a_A - al_A.cross(r) - 2.0 * w_A.cross(r_dot) + w_A.cross(w_A.cross(r)));
  rel_drift_.tail<3>().noalias() = R_A.transpose() * (al_B - al_A - w_A.cross(w_B - w_A));

  // rows = G (X − Y), drift = G (Ẋ − Ẏ) q̇ + Ġ (X − Y) q̇
  G_o_ = exact_orientation_map ? G_exact : Matrix3d(R_star_.transpose());
  rows_.topRows<3>() = XmY_.topRows<3>();
  rows_.bottomRows<3>().noalias() = G_o_ * XmY_.bottomRows<3>();
  drift_.head<3>() = rel_drift_.head<3>();
  drift_.tail<3>().noalias() = G_o_ * rel_drift_.tail<3>();
  if (exact_orientation_map)
    drift_.tail<3>().noalias() +=
        left_jacobian_inverse_derivative(d_.tail<3>(), d_dot_.tail<3>()) * (R_star_.transpose() * rel_vel_.tail<3>());
}

void relative_drift_numeric(const RobotModel& model, RobotData& scratch, RelativePoseKinematics& kin,
                            const Eigen::Ref<const VectorXd>& q, const Eigen::Ref<const VectorXd>& qd,
                            Eigen::Ref<VectorXd> q_scratch, Vector6d& rel_drift, Vector6d& drift, double step) {
  const double speed = qd.cwiseAbs().maxCoeff();
  if (!(speed > 0.0)) {  // at rest (or NaN): no drift
    rel_drift.setZero();
    drift.setZero();
    return;
  }
  const double tau = step / speed;
  // central difference of (X − Y) q̇ and of G(X − Y) q̇ along the motion q(t) = q + t q̇
  Vector6d vel_plus, rows_plus;
  q_scratch = q + tau * qd;
  forward_kinematics(model, scratch, q_scratch, qd);
  kin.compute(model, scratch, qd);
  vel_plus = kin.relative_velocity();
  rows_plus.noalias() = kin.rows() * qd;
  q_scratch = q - tau * qd;
  forward_kinematics(model, scratch, q_scratch, qd);
  kin.compute(model, scratch, qd);
  rel_drift = (vel_plus - kin.relative_velocity()) / (2.0 * tau);
  Vector6d rows_minus;
  rows_minus.noalias() = kin.rows() * qd;
  drift = (rows_plus - rows_minus) / (2.0 * tau);
}

}  // namespace duet::ik
