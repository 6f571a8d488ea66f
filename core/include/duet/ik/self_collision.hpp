#pragma once
// Self-collision rows (docs/self_collision.md): for every checked pair of proxies (collision.hpp)
// closer than the influence distance d_i, the second-order damper (5)-(6) on its distance d_ij,
// one-sided, keeping d_ij ≥ d_s, with the discrete-time look-ahead of the band rows:
//
//   (∂d_ij/∂q) q̈ ≥ max(ω_n²(d_s' − d) − 2ξω_n ḋ, 2(d_s' − d − ḋΔt)/Δt²) − drift_ij
//
// with d_s' = d_s + margin, the margin covering the O(Δt³) error of the look-ahead on the nonlinear
// d_ij(q) as the band's margin does (so that no sample comes closer than d_s itself)
// (constraints.hpp's damper and position look-ahead with d_high = ∞; not the band's invariant-set
// row, which one-sided would demand the whole return into the damper's set in one step). The rows are hard (not relaxable): when
// they conflict with the bimanual band, the least-violation QP relaxes the band. A fixed number of
// rows (max_pairs), filled with the closest pairs inside d_i, the others written free; the cycle's
// closest distance and the pairs it could not give a row are in the report.

#include <vector>

#include "duet/collision.hpp"
#include "duet/ik/constraint_block.hpp"

namespace duet::ik {

// The rows' bound on d̈ for one pair at (d, ḋ), before the drift: the one-sided damper (5)-(6) on
// d ≥ d_low, with the position look-ahead d + ḋΔt + ½d̈Δt² ≥ d_low when `lookahead`.
double self_collision_bound(double d, double d_dot, double d_low, double omega_n, double xi, bool lookahead, double dt);

class SelfCollisionBlock final : public ConstraintBlock {
 public:
  // `cm` and `model` must outlive the block; max_pairs rows.
  SelfCollisionBlock(const RobotModel& model, const collision::CollisionModel& cm, int max_pairs = 8);
  std::string_view name() const override { return "self_collision"; }
  int size() const override { return max_pairs_; }
  void configure(const IKSettings& s) override;
  bool active(const CycleState& state) const override;
  void compute(const CycleState& state, BlockSlice out, CycleReport& report) override;

  const collision::CollisionData& data() const { return cd_; }
  const collision::CollisionModel& collision_model() const { return cm_; }
  // the pairs given rows in the last compute(), in row order (-1 past rows_used())
  const std::vector<int>& row_pairs() const { return row_pairs_; }
  int rows_used() const { return rows_used_; }

 private:
  const collision::CollisionModel& cm_;
  int max_pairs_;
  double d_s_ = 0.02, d_i_ = 0.06, omega_n_ = 20.0, xi_ = 1.0, dt_ = 1e-3;
  bool lookahead_ = true;
  static constexpr double kMargin = 1e-6;  // [NUMERIC] m: 50x the O(Δt³) error seen in E1 (2e-11 m)
  collision::CollisionData cd_;
  std::vector<int> order_, row_pairs_;
  Eigen::RowVectorXd row_;
  int rows_used_ = 0;
};

}  // namespace duet::ik
