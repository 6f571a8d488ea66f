#pragma once
// The classical task-priority hierarchy at the acceleration level (Nakamura, Hanafusa & Yoshikawa;
// Siciliano & Slotine; the cooperative task space of Chiacchio & Chiaverini), `ik.method: nullspace`
// (docs/comparison.md). No QP: a closed form, then the limits by saturation, as such controllers do.
//
//   task 1, the relative pose:   J1 = G(X − Y) (6×n, relative_pose.hpp),  b1 = d̈_cmd − drift
//   task 2, the primary hand:    J2 = J_A (6×n),                          b2 = ẍ_cmd,A − J̇_A q̇  (26)/(29)
//   posture, in what is left:    q̈0 = K_p(q_home − q) − K_d q̇ (the QP methods' posture task and
//                                gains, whatever its weight W3: a hierarchy without it lets the
//                                7 remaining joint directions drift)
//
//   q̈1 = J1# b1                                     the relative task
//   N1 = I − J1# J1                                  its null-space projector
//   J̄2 = J2 N1,  q̈12 = q̈1 + J̄2# (b2 − J2 q̈1)        the primary hand, restricted to N1
//   N12 = N1 − J̄2# J̄2,  q̈ = q̈12 + N12 q̈0            the posture, restricted to both
//
// J# is the damped least-squares inverse Jᵀ(JJᵀ + λ²I)⁻¹ with the damping of Nakamura & Hanafusa /
// Maciejewski: λ² = λ_max²(1 − (σ_min/ε)²) while the smallest singular value σ_min of J is below ε,
// else 0 (the exact pseudo-inverse J⁺ of a full-row-rank J; then N1, N12 are exact orthogonal
// projectors). Damped, N1 is I − J1ᵀ(J1J1ᵀ + λ²I)⁻¹J1, no longer a projector: the lower tasks then
// leak into the relative task, as in every damped hierarchy.
//
// Joint limits (solve_clamped(), the clamping loop of Baerlocher & Boulic): q̈ outside the
// joint-limit damper's bounds lb ≤ q̈ ≤ ub (32)-(33) is clamped on those joints, which then leave the
// hierarchy (their columns of J1, J2 zeroed, their clamped q̈ moved to the right sides, b ← b − J q̈_c)
// and the hierarchy is solved again on the others, until no free joint leaves its bounds (at most
// n passes; without it, IKSettings::clamping_loop = false, the joints are clamped once after the
// hierarchy, the naive way). Then (saturate()) the T-N rows l ≤ M q̈ ≤ u (34)-(35), when present, by saturating
// τ = M q̈ + h to the curve and mapping it back, q̈ ← q̈ + M⁻¹(clamp(Mq̈, l, u) − Mq̈), and a last
// clamp to lb, ub, so the position limits hold; the torque after it may leave the curve again (the
// plant's actuators saturate it). Neither limit knows the tasks' priorities: what the saturation
// takes is taken from every task, the relative pose included.
//
// Nothing allocates once constructed.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cstdint>
#include <vector>

#include "duet/types.hpp"

namespace duet::ik {

class NullspaceHierarchy {
 public:
  explicit NullspaceHierarchy(int nv);
  double damping = 0.05;    // λ_max [NUMERIC]
  double threshold = 0.05;  // ε on σ_min [NUMERIC]

  // The hierarchy's q̈ (before any limit) into qdd().
  void solve(const Eigen::Ref<const Matrix6Xd>& J1, const Vector6d& b1, const Eigen::Ref<const Matrix6Xd>& J2,
             const Vector6d& b2, const Eigen::Ref<const VectorXd>& qdd0);
  // The clamping loop: solve() with the joints that leave [lb, ub] clamped and taken out, repeated
  // until none does. clamped_joints() counts the joints clamped.
  void solve_clamped(const Eigen::Ref<const Matrix6Xd>& J1, const Vector6d& b1, const Eigen::Ref<const Matrix6Xd>& J2,
                     const Vector6d& b2, const Eigen::Ref<const VectorXd>& qdd0, const Eigen::Ref<const VectorXd>& lb,
                     const Eigen::Ref<const VectorXd>& ub);
  // The limits, in place on qdd() (after solve() or solve_clamped()): rows `A` (M, or zero rows when T-N is off) with l ≤ A q̈ ≤ u by
  // saturation, then lb ≤ q̈ ≤ ub by clamping. Returns nothing; saturated_rows() and clamped_joints()
  // count what acted.
  void saturate(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const VectorXd>& l,
                const Eigen::Ref<const VectorXd>& u, const Eigen::Ref<const VectorXd>& lb,
                const Eigen::Ref<const VectorXd>& ub);

  const VectorXd& qdd() const { return qdd_; }
  const MatrixXd& N1() const { return N1_; }
  const MatrixXd& N12() const { return N12_; }
  const Eigen::Matrix<double, Eigen::Dynamic, 6>& J1_inverse() const { return J1_inv_; }
  double lambda1() const { return lambda1_; }  // the damping λ of J1#, of J̄2#
  double lambda2() const { return lambda2_; }
  int saturated_rows() const { return saturated_rows_; }
  int clamped_joints() const { return clamped_joints_; }

 private:
  void solve_tasks(const Eigen::Ref<const Matrix6Xd>& J1, const Vector6d& b1, const Eigen::Ref<const Matrix6Xd>& J2,
                   const Vector6d& b2, const Eigen::Ref<const VectorXd>& qdd0);
  // J# = Jᵀ(JJᵀ + λ²I)⁻¹ into `inv`; returns λ
  double dls_inverse(const Eigen::Ref<const Matrix6Xd>& J, Eigen::Matrix<double, Eigen::Dynamic, 6>& inv);

  Eigen::Matrix<double, Eigen::Dynamic, 6> J1_inv_, J2bar_inv_;
  Matrix6Xd J2bar_, J1c_, J2c_;  // J2 N1; the Jacobians without the clamped joints' columns
  VectorXd qdd0c_, fixed_;        // the posture without them; the clamped joints' q̈ (0 elsewhere)
  std::vector<std::uint8_t> clamped_;
  MatrixXd N1_, N12_;
  VectorXd qdd_, y_, dy_;
  Matrix6d JJt_;
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig_;
  Eigen::LDLT<Matrix6d> ldlt_;
  Eigen::LLT<MatrixXd> llt_;
  double lambda1_ = 0.0, lambda2_ = 0.0;
  int saturated_rows_ = 0, clamped_joints_ = 0;
  bool loop_ = false;  // the last solve was solve_clamped()
};

// The relative pose's acceleration task of nullspace, hierarchical and the objective's W_relative:
// the PD law (26) on d against d*_spring, d̈_cmd = K ⊙ (d*_spring − d) − D ⊙ ḋ, as the target of
// rows q̈ = d̈_cmd − drift; returns that right side b.
Vector6d relative_task_target(const Vector6d& d, const Vector6d& d_dot, const Vector6d& drift,
                              const Vector6d& d_star_spring, const Vector6d& K, const Vector6d& D);

}  // namespace duet::ik
