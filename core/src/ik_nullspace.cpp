#include <algorithm>
#include <cmath>

#include "duet/ik/nullspace.hpp"

namespace duet::ik {

NullspaceHierarchy::NullspaceHierarchy(int nv) : llt_(nv) {
  J1_inv_.setZero(nv, 6);
  J2bar_inv_.setZero(nv, 6);
  J2bar_.setZero(6, nv);
  J1c_.setZero(6, nv);
  J2c_.setZero(6, nv);
  qdd0c_.setZero(nv);
  fixed_.setZero(nv);
  clamped_.assign(static_cast<size_t>(nv), 0);
  N1_.setZero(nv, nv);
  N12_.setZero(nv, nv);
  qdd_.setZero(nv);
  y_.setZero(nv);
  dy_.setZero(nv);
  JJt_.setZero();
}

double NullspaceHierarchy::dls_inverse(const Eigen::Ref<const Matrix6Xd>& J,
                                       Eigen::Matrix<double, Eigen::Dynamic, 6>& inv) {
  // σ_min² = the smallest eigenvalue of JJᵀ; λ² = λ_max²(1 − (σ_min/ε)²) below ε, else 0
  JJt_.noalias() = J * J.transpose();
  eig_.compute(JJt_, Eigen::EigenvaluesOnly);
  const double sigma_min = std::sqrt(std::max(0.0, eig_.eigenvalues()[0]));
  const double ratio = sigma_min / threshold;
  const double lambda2 = ratio < 1.0 ? damping * damping * (1.0 - ratio * ratio) : 0.0;
  // J# = Jᵀ(JJᵀ + λ²I)⁻¹
  JJt_.diagonal().array() += lambda2;
  ldlt_.compute(JJt_);
  const Matrix6d A_inv = ldlt_.solve(Matrix6d::Identity());
  inv.noalias() = J.transpose() * A_inv;
  return std::sqrt(lambda2);
}

void NullspaceHierarchy::solve(const Eigen::Ref<const Matrix6Xd>& J1, const Vector6d& b1,
                               const Eigen::Ref<const Matrix6Xd>& J2, const Vector6d& b2,
                               const Eigen::Ref<const VectorXd>& qdd0) {
  loop_ = false;
  solve_tasks(J1, b1, J2, b2, qdd0);
}

void NullspaceHierarchy::solve_tasks(const Eigen::Ref<const Matrix6Xd>& J1, const Vector6d& b1,
                                     const Eigen::Ref<const Matrix6Xd>& J2, const Vector6d& b2,
                                     const Eigen::Ref<const VectorXd>& qdd0) {
  // task 1: q̈1 = J1# b1, N1 = I − J1# J1
  lambda1_ = dls_inverse(J1, J1_inv_);
  qdd_.noalias() = J1_inv_ * b1;
  N1_.noalias() = J1_inv_ * J1;
  N1_ *= -1.0;
  N1_.diagonal().array() += 1.0;
  // task 2 in N1: J̄2 = J2 N1, q̈12 = q̈1 + J̄2# (b2 − J2 q̈1)
  J2bar_.noalias() = J2 * N1_;
  lambda2_ = dls_inverse(J2bar_, J2bar_inv_);
  const Vector6d r2 = b2 - J2 * qdd_;
  qdd_.noalias() += J2bar_inv_ * r2;
  // the posture in N12 = N1 − J̄2# J̄2
  N12_ = N1_;
  N12_.noalias() -= J2bar_inv_ * J2bar_;
  qdd_.noalias() += N12_ * qdd0;
}

void NullspaceHierarchy::solve_clamped(const Eigen::Ref<const Matrix6Xd>& J1, const Vector6d& b1,
                                       const Eigen::Ref<const Matrix6Xd>& J2, const Vector6d& b2,
                                       const Eigen::Ref<const VectorXd>& qdd0, const Eigen::Ref<const VectorXd>& lb,
                                       const Eigen::Ref<const VectorXd>& ub) {
  const Eigen::Index n = qdd_.size();
  loop_ = true;
  std::fill(clamped_.begin(), clamped_.end(), 0);
  fixed_.setZero();
  J1c_ = J1;
  J2c_ = J2;
  qdd0c_ = qdd0;
  clamped_joints_ = 0;
  for (Eigen::Index pass = 0; pass <= n; ++pass) {
    // the hierarchy on the free joints, the clamped ones' q̈ on the right sides
    const Vector6d b1c = b1 - J1 * fixed_, b2c = b2 - J2 * fixed_;
    solve_tasks(J1c_, b1c, J2c_, b2c, qdd0c_);
    qdd_ += fixed_;  // the clamped joints' rows of the free solve are 0
    bool added = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (clamped_[static_cast<size_t>(i)] || (qdd_[i] >= lb[i] && qdd_[i] <= ub[i])) continue;
      // clamp joint i and take it out of the tasks
      fixed_[i] = std::clamp(qdd_[i], lb[i], ub[i]);
      clamped_[static_cast<size_t>(i)] = 1;
      J1c_.col(i).setZero();
      J2c_.col(i).setZero();
      qdd0c_[i] = 0.0;
      ++clamped_joints_;
      added = true;
    }
    if (!added) break;
  }
  // the clamped joints at their bounds exactly (the last free solve may have moved none of them)
  for (Eigen::Index i = 0; i < n; ++i)
    if (clamped_[static_cast<size_t>(i)]) qdd_[i] = fixed_[i];
}

void NullspaceHierarchy::saturate(const Eigen::Ref<const MatrixXd>& A, const Eigen::Ref<const VectorXd>& l,
                                  const Eigen::Ref<const VectorXd>& u, const Eigen::Ref<const VectorXd>& lb,
                                  const Eigen::Ref<const VectorXd>& ub) {
  // T-N (34)-(35): τ − h = M q̈ saturated to [τ_low − h, τ_high − h], mapped back through M⁻¹
  y_.noalias() = A * qdd_;
  dy_ = y_.cwiseMax(l).cwiseMin(u) - y_;
  saturated_rows_ = 0;
  for (Eigen::Index i = 0; i < dy_.size(); ++i) saturated_rows_ += dy_[i] != 0.0;
  if (saturated_rows_ > 0) {
    llt_.compute(A);  // only rows of M reach here: free rows (T-N off) never saturate
    llt_.solveInPlace(dy_);
    qdd_ += dy_;
  }
  // joint limits (32)-(33): the damper's bounds, by clamping (after solve_clamped, only where the
  // torque saturation moved a joint out again)
  if (!loop_) clamped_joints_ = 0;
  for (Eigen::Index i = 0; i < qdd_.size(); ++i) {
    const double c = std::clamp(qdd_[i], lb[i], ub[i]);
    clamped_joints_ += c != qdd_[i];
    qdd_[i] = c;
  }
}

Vector6d relative_task_target(const Vector6d& d, const Vector6d& d_dot, const Vector6d& drift,
                              const Vector6d& d_star_spring, const Vector6d& K, const Vector6d& D) {
  // (26) on d: d̈_cmd = K ⊙ (d*_spring − d) − D ⊙ ḋ; rows q̈ = d̈_cmd − drift
  return K.cwiseProduct(d_star_spring - d) - D.cwiseProduct(d_dot) - drift;
}

}  // namespace duet::ik
