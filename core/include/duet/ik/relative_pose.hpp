#pragma once
// Relative pose of the secondary hand B in the primary hand A (paper Section II-B to II-E).
//
//   d_p = R_Aᵀ (p_B − p_A)                                   (9), position of B in A
//   d_o = log(R*ᵀ R_Aᵀ R_B)                                  orientation error against R*
//   [ᴬv_B; ᴬω_B] = (X − Y) q̇                                 (19)
//   X = diag(R_Aᵀ, R_Aᵀ) (J_B − J_A)                         (17)  (−J_A, J_B of (11) on our shared q)
//   Y = [rows ((p_B − p_A) ×_i r_A,i)ᵀ ; 0] ʷJ_A              (18)  (= [−R_Aᵀ [p_B − p_A]× ʷJ_A; 0])
//   [ᴬa_B; ᴬα_B] = (X − Y) q̈ + (Ẋ − Ẏ) q̇                     (20)
//
// The exact orientation map (SPEC §2): ḋ_o = J_l⁻¹(d_o) R*ᵀ ᴬω_B. With G = diag(I, J_l⁻¹(d_o) R*ᵀ):
//
//   ḋ = G (X − Y) q̇,      d̈ = rows q̈ + drift,
//   rows  = G (X − Y)                                          (6×n, the QP's bimanual matrix)
//   drift = G (Ẋ − Ẏ) q̇ + Ġ (X − Y) q̇,   Ġ = diag(0, d/dt(J_l⁻¹(d_o)) R*ᵀ)
//
// (Ẋ − Ẏ) q̇ is computed analytically from the hands' classical biases J̇q̇ = [a; α]
// (r = p_B − p_A, ṙ = v_B − v_A):
//   ᴬa_B drift = R_Aᵀ (a_B − a_A − α_A × r − 2 ω_A × ṙ + ω_A × (ω_A × r))
//   ᴬα_B drift = R_Aᵀ (α_B − α_A − ω_A × (ω_B − ω_A))
// and its numerical twin (the paper's way: "the derivative variables are obtained by numerical
// differentiation") by a central difference of (X − Y) q̇ along q̇, in relative_drift_numeric().
//
// With exact_orientation_map = false the rows use the small-angle form G = diag(I, R*ᵀ) of (19) and
// the drift drops the Ġ term (the paper as written).
//
// Frames: A = primary (r_ee), B = secondary (l_ee); all Jacobians J_WF_W, [v; ω] in W.

#include "duet/robot_model.hpp"
#include "duet/types.hpp"

namespace duet::ik {

// d/dt J_l⁻¹(φ) along φ̇ (3×3), the derivative of so3::left_jacobian_inverse.
Matrix3d left_jacobian_inverse_derivative(const Vector3d& phi, const Vector3d& phi_dot);

class RelativePoseKinematics {
 public:
  RelativePoseKinematics(const RobotModel& model, int frame_A, int frame_B);

  // the target of the relative orientation (R* of d_o) and whether rows use the exact map
  void set_R_star(const Matrix3d& R_star) { R_star_ = R_star; }
  const Matrix3d& R_star() const { return R_star_; }
  bool exact_orientation_map = true;

  // Everything below from `data` after forward_kinematics(q, q̇). `qd` is that q̇.
  void compute(const RobotModel& model, const RobotData& data, const Eigen::Ref<const VectorXd>& qd);

  const Isometry3d& X_WA() const { return X_WA_; }
  const Isometry3d& X_WB() const { return X_WB_; }
  const Vector6d& V_WA() const { return V_WA_; }  // [v_A; ω_A] in W
  const Vector6d& V_WB() const { return V_WB_; }
  const Matrix6Xd& J_A() const { return J_A_; }   // J_WA_W
  const Matrix6Xd& J_B() const { return J_B_; }   // J_WB_W
  const Vector6d& bias_A() const { return bias_A_; }  // J̇_A q̇ (classical)
  const Vector6d& bias_B() const { return bias_B_; }

  const Vector6d& d() const { return d_; }            // [d_p; d_o]
  const Vector6d& d_dot() const { return d_dot_; }    // ḋ with the exact map (always)
  const Matrix6Xd& X() const { return X_; }           // (17)
  const Matrix6Xd& Y() const { return Y_; }           // (18)
  const Matrix6Xd& XmY() const { return XmY_; }       // X − Y
  const Vector6d& relative_velocity() const { return rel_vel_; }     // [ᴬv_B; ᴬω_B] (19)
  const Vector6d& relative_drift() const { return rel_drift_; }      // (Ẋ − Ẏ) q̇, analytic
  const Matrix6Xd& rows() const { return rows_; }     // G (X − Y)
  const Vector6d& drift() const { return drift_; }    // d̈ at q̈ = 0 (with the chosen map)
  const Matrix3d& G_o() const { return G_o_; }        // the orientation block of G

 private:
  int frame_A_, frame_B_;
  Matrix3d R_star_ = Matrix3d::Identity();
  Isometry3d X_WA_ = Isometry3d::Identity(), X_WB_ = Isometry3d::Identity();
  Vector6d V_WA_, V_WB_, bias_A_, bias_B_;
  Matrix6Xd J_A_, J_B_, X_, Y_, XmY_, rows_;
  Vector6d d_, d_dot_, rel_vel_, rel_drift_, drift_;
  Matrix3d G_o_;
};

// (Ẋ − Ẏ) q̇ and d̈(q̈ = 0) by central differences along q̇: the configuration moves by ±τ q̇ with
// ‖τ q̇‖∞ = step (rad). `scratch` is a RobotData of `model`; `kin` is a RelativePoseKinematics with
// the same frames and R* as the one checked. Outputs: rel_drift = (Ẋ − Ẏ) q̇, drift = d̈ at q̈ = 0
// with kin's orientation map. Allocates nothing when q_scratch has the size of q.
void relative_drift_numeric(const RobotModel& model, RobotData& scratch, RelativePoseKinematics& kin,
                            const Eigen::Ref<const VectorXd>& q, const Eigen::Ref<const VectorXd>& qd,
                            Eigen::Ref<VectorXd> q_scratch, Vector6d& rel_drift, Vector6d& drift,
                            double step = 1e-5);

}  // namespace duet::ik
