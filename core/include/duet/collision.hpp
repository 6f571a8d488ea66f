#pragma once
// Self-collision geometry of the robot (docs/self_collision.md): one convex proxy per URDF
// <collision> primitive of the chosen links, each a capsule (a segment swept by a sphere; a sphere
// is a capsule of zero length), the pairs that are checked, and per pair
//
//   d_ij(q)     = |x_j − x_i| − r_i − r_j,   x_i, x_j the closest points of the two axis segments
//   ∂d/∂q       = nᵀ (J_j(x_j) − J_i(x_i)),  n = (x_j − x_i) / |x_j − x_i|, J(x) the point Jacobian
//                 of the material point at x (the closest points' sliding is of second order)
//   drift       = d̈ at q̈ = 0, so that d̈ = (∂d/∂q) q̈ + drift: the material points' accelerations
//                 along n, the rotation of n, and the closest points' sliding (ṡ, ṫ from the time
//                 derivative of their optimality conditions)
//
// Fitting (CollisionModel::from_urdf): a cylinder (radius r, length L) becomes the capsule of the
// same radius on its axis segment (it encloses the cylinder), a sphere stays a sphere, a box becomes
// the capsule inscribed along its longest axis (radius half its smallest side, the segment the
// longest side less 2r); meshes are not read. Pairs: every two proxies on links whose URDF tree
// distance is at least min_chain_distance (so neighbours in the chain are never paired), less the
// link pairs excluded by name.
//
// Nothing here includes MuJoCo; compute() and jacobian() allocate nothing.

#include <string>
#include <utility>
#include <vector>

#include "duet/robot_model.hpp"
#include "duet/types.hpp"

namespace duet::collision {

// Closest points of the segments a(s) = a0 + s (a1 − a0), b(t) = b0 + t (b1 − b0), s, t ∈ [0, 1],
// in closed form (the minimum of a convex quadratic over the unit square). Degenerate segments
// (points) are allowed; for parallel segments one of the closest pairs is returned.
struct SegmentPoints {
  double s = 0.0, t = 0.0;
  Vector3d pa, pb;
};
SegmentPoints closest_points(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1);

// A capsule rigidly attached to a link frame: axis from p0_F to p1_F (equal for a sphere).
struct Capsule {
  std::string link;
  int frame = -1;
  Vector3d p0_F, p1_F;
  double radius = 0.0;
  bool sphere() const { return p0_F == p1_F; }
};

// Which links carry proxies and which pairs are checked (models/self_collision.yaml).
struct CollisionSpec {
  std::vector<std::string> links;
  int min_chain_distance = 3;  // ≥ 2: parent and child are never paired
  std::vector<std::pair<std::string, std::string>> exclude;
};

struct Pair {
  int a = -1, b = -1;  // proxy indices, a < b
};

class CollisionModel {
 public:
  // The proxies of spec.links fitted to their URDF collision primitives. Throws InputError (naming
  // the file and the link) for an unknown link, a link without collision primitives, or an excluded
  // pair naming a link not in the list.
  static CollisionModel from_urdf(const RobotModel& model, const CollisionSpec& spec);
  // From proxies given directly (tests); pairs by the same rule.
  CollisionModel(const RobotModel& model, std::vector<Capsule> proxies, const CollisionSpec& spec);

  const std::vector<Capsule>& proxies() const { return proxies_; }
  const std::vector<Pair>& pairs() const { return pairs_; }
  std::string pair_name(int k) const;  // "link_a/link_b"

 private:
  std::vector<Capsule> proxies_;
  std::vector<Pair> pairs_;
};

// One pair's geometry at the current state.
struct PairDistance {
  double d = 0.0;         // m, negative when the capsules overlap
  double axis_gap = 0.0;  // |x_b − x_a|
  double s = 0.0, t = 0.0;
  Vector3d x_a, x_b;      // closest points of the axes, in W
  Vector3d n;             // unit normal from a to b, in W
};

// Workspace of a CollisionModel: the proxies' axis ends in W and the pairs' distances.
class CollisionData {
 public:
  explicit CollisionData(const CollisionModel& cm, int nv);
  std::vector<Vector3d> a0_W, a1_W;   // per proxy
  std::vector<PairDistance> pairs;    // per pair
  int closest = -1;                   // the pair of the smallest d, after compute()
  double min_distance() const { return closest >= 0 ? pairs[closest].d : 0.0; }
  // scratch of jacobian()
  Matrix6Xd J_a, J_b;
};

// Every pair's distance at data's q (after forward_kinematics).
void compute(const CollisionModel& cm, const RobotModel& model, const RobotData& data, CollisionData& cd);

// Pair k after compute(): ∂d/∂q into `row` (1 × nv), ḋ and the drift (d̈ at q̈ = 0) at data's (q, q̇).
struct DistanceRates {
  double d_dot = 0.0, drift = 0.0;
};
DistanceRates jacobian(const CollisionModel& cm, const RobotModel& model, const RobotData& data, CollisionData& cd,
                       int k, Eigen::Ref<Eigen::RowVectorXd> row);

}  // namespace duet::collision
