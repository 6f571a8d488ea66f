// BimanualIK's solves, one per method (bimanual_ik.hpp, docs/comparison.md): how q̈ is found from
// the objective (31) and the blocks' rows once step() has built them.

#include <algorithm>
#include <cmath>

#include "duet/ik/bimanual_ik.hpp"

namespace duet::ik {

Vector6d BimanualIK::relative_task() const {
  // b_rel = d̈_cmd − drift, d̈_cmd = K ⊙ (d*_spring − d) − D ⊙ ḋ: the relative pose's PD task (26)
  return relative_task_target(kin_.d(), kin_.d_dot(), kin_.drift(), band_->rows().d_star_spring(), settings_.K,
                              settings_.D);
}

void BimanualIK::add_relative_objective() {
  // + ‖G(X − Y) q̈ − b_rel‖²_Wrel: H += RᵀWR, g −= RᵀW b_rel (R = G(X − Y)); W_relative = 0 adds nothing
  const Vector6d& w = settings_.W_relative;
  if (settings_.mode == Mode::Nullspace || (w.array() == 0.0).all()) return;
  const Vector6d b = relative_task();
  const Matrix6Xd& R = kin_.rows();
  auto WR = WJ_.topRows<6>();  // free scratch once the hands' terms are built
  WR.noalias() = w.asDiagonal() * R;
  problem_.H.noalias() += R.transpose() * WR;
  problem_.g.noalias() -= WR.transpose() * b;
}

const qp::Result& BimanualIK::solve_relaxed(qp::Problem& relaxed, qp::Solver& solver, CycleReport& r) {
  relaxed.H.topLeftCorner(n_, n_) = problem_.H;
  relaxed.g.head(n_) = problem_.g;
  relaxed.C.leftCols(n_) = problem_.C;
  relaxed.l = problem_.l;
  relaxed.u = problem_.u;
  relaxed.lb.head(n_) = problem_.lb;
  relaxed.ub.head(n_) = problem_.ub;
  const qp::Result& res = solver.solve(relaxed);
  r.iterations += res.iterations;
  return res;
}

bool BimanualIK::solve_qp(CycleReport& r) {
  // problem_; on failure the least-violation QP with slack s on the rows of the blocks relaxed
  // first; if that is infeasible too, the one with slack on the relax-last blocks' rows as well
  const qp::Result& res = solver_.solve(problem_);
  r.status = res.status;
  r.iterations += res.iterations;
  if (res.status == qp::Status::Optimal && res.x.allFinite()) {
    qdd_ref_ = res.x;
    r.outcome = CycleOutcome::Solved;
    r.active_rows = res.active_rows;
    r.active_bounds = res.active_bounds;
    return true;
  }
  if (!relaxable_active_) return false;
  const qp::Result* rel = &solve_relaxed(relaxed_, relaxed_solver_, r);
  const bool relax_last = rel->status == qp::Status::Infeasible && relax_last_active_;
  if (relax_last) rel = &solve_relaxed(relaxed_last_, relaxed_last_solver_, r);
  r.relaxed_status = rel->status;
  if (rel->status != qp::Status::Optimal || !rel->x.allFinite()) return false;
  qdd_ref_ = rel->x.head(n_);
  r.max_slack = 0.0;  // ‖s‖∞ (a scalar loop: GCC 12 warns on Eigen's AVX-512 max over a dynamic tail)
  for (Eigen::Index i = n_; i < rel->x.size(); ++i) r.max_slack = std::max(r.max_slack, std::abs(rel->x[i]));
  // blocks_[0] is the band; inactive, its free rows leave their slack at 0
  const BlockPlace& band = layout_.places()[0];
  if (band.slack >= 0) r.band_slack = rel->x.segment<6>(n_ + band.slack);
  if (relax_last && tn_block_ >= 0) {
    const BlockPlace& tn = layout_.places()[static_cast<size_t>(tn_block_)];
    for (int i = 0; i < tn.size; ++i) {
      const double s = std::abs(rel->x[n_ + tn.slack + i]);
      if (s > r.torque_slack) r.torque_slack = s, r.torque_slack_joint = i;
    }
  }
  r.outcome = CycleOutcome::Relaxed;
  r.active_rows = rel->active_rows;
  r.active_bounds = rel->active_bounds;
  return true;
}

bool BimanualIK::solve_hierarchical(CycleReport& r) {
  // level 1: min ‖R q̈ − b_rel‖² + ε‖q̈ − q̈_ref,pre‖² under the T-N rows and the joint-limit bounds
  // (the band's rows 0-5 are free: the band block is not active in this method)
  const Matrix6Xd& R = kin_.rows();
  const Vector6d b = relative_task();
  const double eps = settings_.hierarchy_regularization;
  level1_.H.noalias() = R.transpose() * R;
  level1_.H.diagonal().array() += eps;
  level1_.g.noalias() = R.transpose() * b;
  level1_.g = -level1_.g - eps * qdd_ref_;
  level1_.C = problem_.C;
  level1_.l = problem_.l;
  level1_.u = problem_.u;
  level1_.lb = problem_.lb;
  level1_.ub = problem_.ub;
  const qp::Result& res1 = level1_solver_.solve(level1_);
  r.level1_status = res1.status;
  r.iterations += res1.iterations;
  if (res1.status == qp::Status::Optimal && res1.x.allFinite()) {
    // level 2: (31) with the level-1 optimum kept, R q̈ = R q̈₁* ± tolerance on rows 0-5 (relaxable:
    // if the tolerance is too tight for the solver, the least-violation QP keeps it nearest)
    const BlockPlace& band = layout_.places().front();
    const Vector6d y = R * res1.x;
    problem_.C.middleRows(band.offset, 6) = R;
    problem_.l.segment(band.offset, 6) = y.array() - settings_.hierarchy_tolerance;
    problem_.u.segment(band.offset, 6) = y.array() + settings_.hierarchy_tolerance;
    relaxable_active_ = true;
  }
  // level 1 failed (the hard rows alone are infeasible): level 2 without the relative rows
  return solve_qp(r);
}

bool BimanualIK::solve_nullspace(CycleReport& r) {
  // the task-priority closed form (nullspace.hpp): relative pose, then the primary hand (its rows of
  // the objective's right side, ẍ_cmd,A − J̇_A q̇), then the posture task; then the limits the
  // blocks built: T-N rows by saturation, the joint-limit bounds by clamping
  if (settings_.clamping_loop) {
    nullspace_.solve_clamped(kin_.rows(), relative_task(), kin_.J_A(), rhs_.head<6>(), qdd_posture_, problem_.lb,
                             problem_.ub);
  } else {
    nullspace_.solve(kin_.rows(), relative_task(), kin_.J_A(), rhs_.head<6>(), qdd_posture_);
  }
  if (tn_block_ >= 0) {
    const BlockPlace& tn = layout_.places()[static_cast<size_t>(tn_block_)];
    nullspace_.saturate(problem_.C.middleRows(tn.offset, tn.size), problem_.l.segment(tn.offset, tn.size),
                        problem_.u.segment(tn.offset, tn.size), problem_.lb, problem_.ub);
  } else {
    nullspace_.saturate(problem_.C.topRows(0), problem_.l.head(0), problem_.u.head(0), problem_.lb, problem_.ub);
  }
  if (!nullspace_.qdd().allFinite()) return false;
  qdd_ref_ = nullspace_.qdd();
  r.status = qp::Status::Optimal;  // no QP: the closed form always gives q̈
  r.outcome = CycleOutcome::Solved;
  r.active_rows = nullspace_.saturated_rows();
  r.active_bounds = nullspace_.clamped_joints();
  return true;
}

}  // namespace duet::ik
