#include <cmath>
#include <limits>
#include <sstream>

#include "duet/ik/balance.hpp"
#include "duet/ik/bimanual_ik.hpp"

namespace duet::ik {

namespace {

// the outward unit normal of the edge a → b of a counter-clockwise polygon; 0 when a = b
Eigen::Vector2d outward_normal(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double length = e.norm();
  if (length == 0.0) return Eigen::Vector2d::Zero();
  return Eigen::Vector2d(e.y(), -e.x()) / length;
}

}  // namespace

void support_edges(const Eigen::Matrix<double, 2, 4>& support, double margin, Eigen::Matrix<double, 2, 4>& normals,
                   Eigen::Vector4d& offsets) {
  for (int k = 0; k < 4; ++k) {
    normals.col(k) = outward_normal(support.col(k), support.col((k + 1) % 4));
    offsets[k] = normals.col(k).isZero() ? 0.0 : normals.col(k).dot(support.col(k)) - margin;
  }
}

std::string support_polygon_error(const Eigen::Matrix<double, 2, 4>& support, double margin) {
  if (!support.allFinite()) return "vertices must be finite";
  Eigen::Matrix<double, 2, 4> normals;
  Eigen::Vector4d offsets;
  support_edges(support, margin, normals, offsets);
  int edges = 0;
  for (int k = 0; k < 4; ++k) edges += normals.col(k).isZero() ? 0 : 1;
  if (edges < 3) return "needs at least three distinct vertices";
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d n = normals.col(k);
    if (n.isZero()) continue;
    const double c = offsets[k];
    for (int j = 0; j < 4; ++j) {
      // every vertex on the inner side of every edge (convex, counter-clockwise) ...
      if (n.dot(support.col(j)) > n.dot(support.col(k)) + 1e-12) {
        std::ostringstream what;
        what << "vertices must go round a convex polygon counter-clockwise (vertex " << j
             << " is outside the edge from vertex " << k << ")";
        return what.str();
      }
    }
    // ... and the polygon's centroid strictly inside the shrunk edge
    if (n.dot(support.rowwise().mean()) >= c) {
      std::ostringstream what;
      what << "the polygon is too small for the margin " << margin << " m (edge from vertex " << k << ")";
      return what.str();
    }
  }
  return "";
}

BalanceBlock::BalanceBlock(const RobotModel& model) : A_(Matrix6Xd::Zero(6, model.nv())) {}

void BalanceBlock::configure(const IKSettings& s) { support_edges(s.balance.support, s.balance.margin, n_, c_); }

bool BalanceBlock::active(const CycleState& state) const { return state.settings.balance.enabled; }

void BalanceBlock::compute(const CycleState& state, BlockSlice out, CycleReport& /*report*/) {
  // [F; N] = A q̈ + b: the ground's wrench on the base about W's origin (base_wrench). The T-N block,
  // registered before this one, has run crba and nonlinear_effects on the cycle's data at (q, q̇)
  if (state.settings.torque_speed)
    base_wrench_from_dynamics(state.model, state.data, A_, b_);
  else
    base_wrench(state.model, state.data, state.q, state.qd, A_, b_);
  auto C = out.C();
  auto upper = out.upper();
  out.lower().setConstant(-std::numeric_limits<double>::infinity());
  for (int k = 0; k < 4; ++k) {
    const double nx = n_(0, k), ny = n_(1, k), c = c_[k];
    if (nx == 0.0 && ny == 0.0) {  // a repeated vertex: no edge, a free row
      C.row(k).setZero();
      upper[k] = std::numeric_limits<double>::infinity();
      continue;
    }
    // −n_x N_y + n_y N_x − c F_z ≤ 0, with [F; N] = A q̈ + b
    C.row(k) = -nx * A_.row(4) + ny * A_.row(3) - c * A_.row(2);
    upper[k] = -(-nx * b_[4] + ny * b_[3] - c * b_[2]);
  }
}

}  // namespace duet::ik
