#include <algorithm>
#include <limits>
#include <numeric>

#include "duet/ik/bimanual_ik.hpp"
#include "duet/ik/constraints.hpp"
#include "duet/ik/self_collision.hpp"

namespace duet::ik {

double self_collision_bound(double d, double d_dot, double d_low, double omega_n, double xi, bool lookahead, double dt) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double damper = damper_bounds(d, d_dot, d_low, kInf, omega_n, xi).lower;
  return lookahead ? std::max(damper, lookahead_bounds(d, d_dot, d_low, kInf, dt).lower) : damper;
}

SelfCollisionBlock::SelfCollisionBlock(const RobotModel& model, const collision::CollisionModel& cm, int max_pairs)
    : cm_(cm),
      max_pairs_(max_pairs),
      cd_(cm, model.nv()),
      order_(cm.pairs().size()),
      row_pairs_(static_cast<std::size_t>(max_pairs), -1),
      row_(Eigen::RowVectorXd::Zero(model.nv())) {}

void SelfCollisionBlock::configure(const IKSettings& s) {
  d_s_ = s.self_collision.safety_distance;
  d_i_ = s.self_collision.influence_distance;
  omega_n_ = s.self_collision.omega_n;
  xi_ = s.self_collision.xi;
  dt_ = s.dt;
  lookahead_ = s.lookahead;
}

bool SelfCollisionBlock::active(const CycleState& state) const { return state.settings.self_collision.enabled; }

void SelfCollisionBlock::compute(const CycleState& state, BlockSlice out, CycleReport& report) {
  // d_ij of every pair at the reference; the closest ones inside d_i get the rows
  collision::compute(cm_, state.model, state.data, cd_);
  std::iota(order_.begin(), order_.end(), 0);
  const auto by_distance = [this](int a, int b) { return cd_.pairs[a].d < cd_.pairs[b].d; };
  const auto inside = std::partition(order_.begin(), order_.end(), [this](int k) { return cd_.pairs[k].d < d_i_; });
  const int n_inside = static_cast<int>(inside - order_.begin());
  rows_used_ = std::min(n_inside, max_pairs_);
  std::partial_sort(order_.begin(), order_.begin() + rows_used_, inside, by_distance);

  auto C = out.C();
  auto lower = out.lower();
  auto upper = out.upper();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < max_pairs_; ++i) {
    if (i >= rows_used_) {
      row_pairs_[i] = -1;
      C.row(i).setZero();
      lower[i] = -kInf;
      upper[i] = kInf;
      continue;
    }
    const int k = order_[i];
    row_pairs_[i] = k;
    const collision::DistanceRates rates = collision::jacobian(cm_, state.model, state.data, cd_, k, row_);
    // (5)-(6) on d_ij, one-sided (d_high = ∞), and the position look-ahead: d(t + Δt) ≥ d_s' with q̈
    // held. Not the band's invariant-set row: one-sided, it always "meets" the others and would ask
    // for the whole return into the set in one step (beyond the T-N rows when approaching fast)
    const double bound = self_collision_bound(cd_.pairs[k].d, rates.d_dot, d_s_ + kMargin, omega_n_, xi_, lookahead_, dt_);
    C.row(i) = row_;
    lower[i] = bound - rates.drift;
    upper[i] = kInf;
  }
  report.self_collision_rows = rows_used_;
  report.self_collision_unrowed = n_inside - rows_used_;
  report.self_collision_min_distance = cd_.min_distance();
  report.self_collision_pair = cd_.closest;
}

}  // namespace duet::ik
