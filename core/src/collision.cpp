#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "duet/collision.hpp"
#include "duet/error.hpp"

namespace duet::collision {

namespace {

constexpr double kTiny = 1e-12;  // [NUMERIC] m²: a segment shorter than 1 µm is a point

double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

// depth of a frame in the URDF tree (the root link is 0)
int depth(const RobotModel& model, int f) {
  int n = 0;
  for (; model.frames()[f].parent >= 0; f = model.frames()[f].parent) ++n;
  return n;
}

// the number of joints between two links in the URDF tree
int chain_distance(const RobotModel& model, int a, int b) {
  int da = depth(model, a), db = depth(model, b), n = 0;
  for (; da > db; --da, ++n) a = model.frames()[a].parent;
  for (; db > da; --db, ++n) b = model.frames()[b].parent;
  for (; a != b; n += 2) {
    a = model.frames()[a].parent;
    b = model.frames()[b].parent;
  }
  return n;
}

// a URDF primitive as a capsule in its link's frame (the header's fitting rule)
Capsule fit(const RobotModel& model, const RobotModel::Shape& s) {
  Capsule c;
  c.frame = s.frame;
  c.link = model.frames()[s.frame].name;
  Vector3d axis_S = Vector3d::Zero();  // half the segment, in the shape's frame
  switch (s.kind) {
    case RobotModel::Shape::Kind::Sphere: c.radius = s.size[0]; break;
    case RobotModel::Shape::Kind::Cylinder:
      c.radius = s.size[0];
      axis_S.z() = 0.5 * s.size[1];
      break;
    case RobotModel::Shape::Kind::Box: {
      // inscribed along the longest side: radius half the smallest side
      Eigen::Index longest = 0, smallest = 0;
      s.size.maxCoeff(&longest);
      s.size.minCoeff(&smallest);
      c.radius = 0.5 * s.size[smallest];
      axis_S[longest] = std::max(0.0, 0.5 * s.size[longest] - c.radius);
      break;
    }
  }
  c.p0_F = s.p_FS - s.R_FS * axis_S;
  c.p1_F = s.p_FS + s.R_FS * axis_S;
  return c;
}

}  // namespace

SegmentPoints closest_points(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1) {
  // minimise |r0 + s e_a − t e_b|², r0 = a0 − b0, over the unit square: the stationary point of the
  // quadratic (A s − B t + C = 0, −B s + E t − F = 0), its s clamped, t from s and clamped, then s
  // again from the clamped t; the function is convex, so this is its minimum over the square
  const Vector3d e_a = a1 - a0, e_b = b1 - b0, r0 = a0 - b0;
  const double A = e_a.squaredNorm(), E = e_b.squaredNorm(), B = e_a.dot(e_b), C = e_a.dot(r0), F = e_b.dot(r0);
  double s = 0.0, t = 0.0;
  if (A <= kTiny && E <= kTiny) {
    // two points
  } else if (A <= kTiny) {
    t = clamp01(F / E);
  } else if (E <= kTiny) {
    s = clamp01(-C / A);
  } else {
    const double det = A * E - B * B;  // ≥ 0; 0 for parallel axes, where s = 0 is one solution
    s = det > kTiny * A * E ? clamp01((B * F - C * E) / det) : 0.0;
    t = (B * s + F) / E;
    if (t < 0.0) {
      t = 0.0;
      s = clamp01(-C / A);
    } else if (t > 1.0) {
      t = 1.0;
      s = clamp01((B - C) / A);
    }
  }
  return {s, t, a0 + s * e_a, b0 + t * e_b};
}

CollisionModel::CollisionModel(const RobotModel& model, std::vector<Capsule> proxies, const CollisionSpec& spec)
    : proxies_(std::move(proxies)) {
  std::set<std::pair<std::string, std::string>> excluded;
  for (const auto& [x, y] : spec.exclude) {
    excluded.emplace(x, y);
    excluded.emplace(y, x);
  }
  const int n = static_cast<int>(proxies_.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const Capsule &A = proxies_[a], &B = proxies_[b];
      if (A.frame == B.frame || excluded.count({A.link, B.link})) continue;
      if (chain_distance(model, A.frame, B.frame) < spec.min_chain_distance) continue;
      pairs_.push_back({a, b});
    }
  }
}

CollisionModel CollisionModel::from_urdf(const RobotModel& model, const CollisionSpec& spec) {
  std::vector<Capsule> proxies;
  const std::set<std::string> links(spec.links.begin(), spec.links.end());
  for (const std::string& link : spec.links) {
    const int f = model.frame_id(link);  // throws for an unknown link
    const std::size_t before = proxies.size();
    for (const RobotModel::Shape& s : model.collision_shapes())
      if (s.frame == f) proxies.push_back(fit(model, s));
    if (proxies.size() == before)
      throw InputError(model.urdf_path(), link, "the link has no <collision> box, cylinder or sphere");
  }
  for (const auto& [x, y] : spec.exclude)
    for (const std::string& l : {x, y})
      if (!links.count(l)) throw InputError(model.urdf_path(), l, "an excluded pair names a link without a proxy");
  if (spec.min_chain_distance < 2)
    throw InputError(model.urdf_path(), "min_chain_distance", "must be >= 2 (neighbours are never paired)");
  return CollisionModel(model, std::move(proxies), spec);
}

std::string CollisionModel::pair_name(int k) const {
  if (k < 0 || k >= static_cast<int>(pairs_.size())) return "";
  return proxies_[pairs_[k].a].link + "/" + proxies_[pairs_[k].b].link;
}

CollisionData::CollisionData(const CollisionModel& cm, int nv)
    : a0_W(cm.proxies().size()), a1_W(cm.proxies().size()), pairs(cm.pairs().size()), J_a(6, nv), J_b(6, nv) {}

void compute(const CollisionModel& cm, const RobotModel& model, const RobotData& data, CollisionData& cd) {
  // the axes in W
  const auto& proxies = cm.proxies();
  for (std::size_t i = 0; i < proxies.size(); ++i) {
    const Isometry3d& X_WF = frame_pose(model, data, proxies[i].frame);
    cd.a0_W[i] = X_WF * proxies[i].p0_F;
    cd.a1_W[i] = X_WF * proxies[i].p1_F;
  }
  // d_ij = |x_j − x_i| − r_i − r_j at the axes' closest points
  cd.closest = -1;
  for (std::size_t k = 0; k < cm.pairs().size(); ++k) {
    const Pair& p = cm.pairs()[k];
    const SegmentPoints sp = closest_points(cd.a0_W[p.a], cd.a1_W[p.a], cd.a0_W[p.b], cd.a1_W[p.b]);
    PairDistance& pd = cd.pairs[k];
    pd.s = sp.s;
    pd.t = sp.t;
    pd.x_a = sp.pa;
    pd.x_b = sp.pb;
    const Vector3d r = sp.pb - sp.pa;
    pd.axis_gap = r.norm();
    // [NUMERIC] axes that cross (deep overlap): any unit normal; the rows are then only indicative
    pd.n = pd.axis_gap > 1e-9 ? Vector3d(r / pd.axis_gap) : Vector3d::UnitX();
    pd.d = pd.axis_gap - proxies[p.a].radius - proxies[p.b].radius;
    if (cd.closest < 0 || pd.d < cd.pairs[cd.closest].d) cd.closest = static_cast<int>(k);
  }
}

namespace {

// a material point x of a frame: its velocity and its acceleration at q̈ = 0, in W
struct PointMotion {
  Vector3d v, beta, w;  // w: the frame's angular velocity
};
PointMotion point_motion(const RobotModel& model, const RobotData& data, int frame, const Vector3d& x) {
  const Vector6d V = frame_velocity(model, data, frame), Abias = frame_acceleration_bias(model, data, frame);
  const Vector3d r = x - frame_pose(model, data, frame).translation();
  const Vector3d w = V.tail<3>();
  // v_x = v_o + ω × r;  β_x = a_o + α × r + ω × (ω × r)
  return {V.head<3>() + w.cross(r), Abias.head<3>() + Abias.tail<3>().cross(r) + w.cross(w.cross(r)), w};
}

}  // namespace

DistanceRates jacobian(const CollisionModel& cm, const RobotModel& model, const RobotData& data, CollisionData& cd,
                       int k, Eigen::Ref<Eigen::RowVectorXd> row) {
  const Pair& p = cm.pairs()[k];
  const PairDistance& pd = cd.pairs[k];
  const int fa = cm.proxies()[p.a].frame, fb = cm.proxies()[p.b].frame;
  const Vector3d& n = pd.n;

  // ∂d/∂q = nᵀ(J_b(x_b) − J_a(x_a)), J(x) = J_v − [x − o]× J_ω, so nᵀJ(x) = nᵀJ_v + ((x − o) × n)ᵀ J_ω
  frame_jacobian(model, data, fa, cd.J_a);
  frame_jacobian(model, data, fb, cd.J_b);
  const Vector3d ra = pd.x_a - frame_pose(model, data, fa).translation();
  const Vector3d rb = pd.x_b - frame_pose(model, data, fb).translation();
  row.noalias() = n.transpose() * cd.J_b.topRows<3>() + rb.cross(n).transpose() * cd.J_b.bottomRows<3>();
  row.noalias() -= n.transpose() * cd.J_a.topRows<3>() + ra.cross(n).transpose() * cd.J_a.bottomRows<3>();

  // the material points' motion and the axes' directions e (material vectors: ė = ω × e)
  const PointMotion ma = point_motion(model, data, fa, pd.x_a), mb = point_motion(model, data, fb, pd.x_b);
  const Vector3d e_a = cd.a1_W[p.a] - cd.a0_W[p.a], e_b = cd.a1_W[p.b] - cd.a0_W[p.b];
  const Vector3d ed_a = ma.w.cross(e_a), ed_b = mb.w.cross(e_b);
  const Vector3d w = mb.v - ma.v;
  const Vector3d r = pd.x_b - pd.x_a;

  // the closest points' sliding: d/dt of the optimality conditions r·e_a = 0 (s inside (0, 1)) and
  // r·e_b = 0 (t inside), with ṙ = w + ṫ e_b − ṡ e_a:  −A ṡ + B ṫ = −g_a,  −B ṡ + E ṫ = −g_b
  const double A = e_a.squaredNorm(), E = e_b.squaredNorm(), B = e_a.dot(e_b);
  const double g_a = w.dot(e_a) + r.dot(ed_a), g_b = w.dot(e_b) + r.dot(ed_b);
  const bool s_free = A > kTiny && pd.s > 0.0 && pd.s < 1.0, t_free = E > kTiny && pd.t > 0.0 && pd.t < 1.0;
  double s_dot = 0.0, t_dot = 0.0;
  const double det = B * B - A * E;
  if (s_free && t_free && std::abs(det) > kTiny * A * E) {
    s_dot = (B * g_b - E * g_a) / det;
    t_dot = (A * g_b - B * g_a) / det;
  } else if (s_free) {
    s_dot = g_a / A;
  } else if (t_free) {
    t_dot = -g_b / E;
  }

  // ḋ = n·w (n ⊥ e at a free parameter, ṡ = 0 at a clamped one);
  // d̈ − (∂d/∂q) q̈ = n·(β_b − β_a) + ṙᵀ(I − nnᵀ)w / |r| + ṫ n·(ω_b × e_b) − ṡ n·(ω_a × e_a)
  DistanceRates out;
  out.d_dot = n.dot(w);
  const Vector3d r_dot = w + t_dot * e_b - s_dot * e_a;
  out.drift = n.dot(mb.beta - ma.beta) + t_dot * n.dot(ed_b) - s_dot * n.dot(ed_a);
  if (pd.axis_gap > 1e-9) out.drift += (r_dot.dot(w) - n.dot(r_dot) * n.dot(w)) / pd.axis_gap;
  return out;
}

}  // namespace duet::collision
