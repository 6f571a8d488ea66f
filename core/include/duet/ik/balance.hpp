#pragma once
// Balance rows (duet's addition; docs/controller.md "Balance"). The controller's model is fixed to
// its base, but the plant's base stands on its wheels and casters: the wrench [F; N] (about W's
// origin) that the ground must give to hold the base still while the joints move with q̈ is
// affine in q̈ (base_wrench, robot_model.hpp). Its centre of pressure on the floor (W's z = 0)
// is p = (−N_y, N_x) / F_z. For each edge k of the support polygon, with outward normal n_k and
// vertex v_k, the rows keep p `margin` inside:
//
//   n_k · p ≤ n_k · v_k − margin   ⇔   −n_x N_y + n_y N_x − (n_k · v_k − margin) F_z ≤ 0   (F_z > 0)
//
// four rows linear in q̈, hard (not relaxable): when they conflict with the band, the band relaxes.
// Relaxable rows (in metres of the centre of pressure, cheap next to the band) were tried: where the
// band and the rows cannot both hold, moving the rows let the robot fall (docs/fidelity.md).
// A base whose centre of pressure reaches an edge pivots about it: the plant's base tips and lands
// again, and the impact reaches every joint (docs/fidelity.md).

#include <string>

#include "duet/ik/constraint_block.hpp"

namespace duet::ik {

// "" when `support` (four vertices, columns) is a convex counter-clockwise polygon of at least three
// distinct vertices whose edges moved in by `margin` still leave room (the mean of its vertices
// strictly inside every moved edge); else what is wrong with it. A repeated vertex (a triangle) is
// allowed.
std::string support_polygon_error(const Eigen::Matrix<double, 2, 4>& support, double margin);

// The edges k (from vertex k to k + 1) of `support`: outward unit normals n_k (columns; 0 for a
// repeated vertex) and offsets n_k · v_k − margin (0 for a repeated vertex).
void support_edges(const Eigen::Matrix<double, 2, 4>& support, double margin, Eigen::Matrix<double, 2, 4>& normals,
                   Eigen::Vector4d& offsets);

class BalanceBlock final : public ConstraintBlock {
 public:
  explicit BalanceBlock(const RobotModel& model);
  std::string_view name() const override { return "balance"; }
  int size() const override { return 4; }
  void configure(const IKSettings& s) override;
  bool active(const CycleState& state) const override;
  void compute(const CycleState& state, BlockSlice out, CycleReport& report) override;

  // the rows' edges (support_edges)
  const Eigen::Matrix<double, 2, 4>& normals() const { return n_; }
  const Eigen::Vector4d& offsets() const { return c_; }

 private:
  Matrix6Xd A_;
  Vector6d b_ = Vector6d::Zero();
  Eigen::Matrix<double, 2, 4> n_ = Eigen::Matrix<double, 2, 4>::Zero();
  Eigen::Vector4d c_ = Eigen::Vector4d::Zero();
};

}  // namespace duet::ik
