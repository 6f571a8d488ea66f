// The self-collision model (collision.hpp): closest points of segments against a direct numerical
// minimisation, the proxies against the primitives they are fitted to, the pair rule against an
// independent walk of the URDF tree, ∂d/∂q, ḋ and the drift against central differences, and the
// one-sided discrete-time damper on a double integrator.
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "duet/collision.hpp"
#include "duet/ik/constraints.hpp"
#include "duet/ik/self_collision.hpp"
#include "ik_test_util.hpp"

namespace duet::collision {
namespace {

using test::duet_collision_model;
using test::duet_model;

// min over t of |a(s) − b(t)| by ternary search (convex in t), then over s the same (the minimum
// over t of a jointly convex function is convex in s)
double brute_distance(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1) {
  const auto at_s = [&](double s) {
    const Vector3d p = a0 + s * (a1 - a0);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 200; ++i) {
      const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
      if ((p - b0 - m1 * (b1 - b0)).norm() < (p - b0 - m2 * (b1 - b0)).norm()) hi = m2; else lo = m1;
    }
    return (p - b0 - 0.5 * (lo + hi) * (b1 - b0)).norm();
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (at_s(m1) < at_s(m2)) hi = m2; else lo = m1;
  }
  return at_s(0.5 * (lo + hi));
}

TEST(Collision, SegmentClosestPointsAreTheMinimum) {
  test::Random rnd(7);
  for (int trial = 0; trial < 300; ++trial) {
    Vector3d a0 = rnd.vec3(0.3), a1 = rnd.vec3(0.3), b0 = rnd.vec3(0.3), b1 = rnd.vec3(0.3);
    if (trial % 10 == 1) a1 = a0;                                    // a point and a segment
    if (trial % 10 == 2) b1 = b0;                                    // a segment and a point
    if (trial % 10 == 3) a1 = a0, b1 = b0;                           // two points
    if (trial % 10 == 4) b1 = b0 + 0.7 * (a1 - a0);                  // parallel
    if (trial % 10 == 5) b0 = a0 + 0.2 * (a1 - a0), b1 = a0 + 1.4 * (a1 - a0);  // collinear, overlapping
    const SegmentPoints sp = closest_points(a0, a1, b0, b1);
    SCOPED_TRACE(trial);
    EXPECT_GE(sp.s, 0.0);
    EXPECT_LE(sp.s, 1.0);
    EXPECT_GE(sp.t, 0.0);
    EXPECT_LE(sp.t, 1.0);
    EXPECT_LT((sp.pa - (a0 + sp.s * (a1 - a0))).norm(), 1e-15);
    EXPECT_LT((sp.pb - (b0 + sp.t * (b1 - b0))).norm(), 1e-15);
    EXPECT_NEAR((sp.pb - sp.pa).norm(), brute_distance(a0, a1, b0, b1), 1e-9);
  }
}

// the distance of x from a proxy's surface, in its link frame (negative inside)
double capsule_signed_distance(const Capsule& c, const Vector3d& x) {
  return (closest_points(c.p0_F, c.p1_F, x, x).pa - x).norm() - c.radius;
}

TEST(Collision, ProxiesEncloseCylindersAndSpheresAndAreInscribedInBoxes) {
  const RobotModel& m = duet_model();
  const CollisionModel& cm = duet_collision_model();
  test::Random rnd(3);
  int checked = 0;
  for (const RobotModel::Shape& s : m.collision_shapes()) {
    // the proxy fitted to this shape: the one of its link whose centre is the shape's origin
    const Capsule* c = nullptr;
    for (const Capsule& p : cm.proxies())
      if (p.frame == s.frame && (0.5 * (p.p0_F + p.p1_F) - s.p_FS).norm() < 1e-12) c = &p;
    if (c == nullptr) continue;
    ++checked;
    for (int i = 0; i < 2000; ++i) {
      const Vector3d u = rnd.vec3(1.0);
      Vector3d x_S;  // a point on the shape's surface (cylinder, sphere) or inside the box
      if (s.kind == RobotModel::Shape::Kind::Sphere) {
        x_S = s.size[0] * u.normalized();
      } else if (s.kind == RobotModel::Shape::Kind::Cylinder) {
        const Vector3d radial(u.x(), u.y(), 0.0);
        x_S = s.size[0] * radial.normalized() + Vector3d(0.0, 0.0, 0.5 * s.size[1] * u.z());
      } else {
        // a point of the capsule's surface must lie in the box
        const Vector3d p_F = c->p0_F + 0.5 * (u.x() + 1.0) * (c->p1_F - c->p0_F) + c->radius * rnd.vec3(1.0).normalized();
        const Vector3d p_S = s.R_FS.transpose() * (p_F - s.p_FS);
        EXPECT_TRUE((p_S.cwiseAbs().array() <= 0.5 * s.size.array() + 1e-12).all()) << c->link;
        continue;
      }
      EXPECT_LE(capsule_signed_distance(*c, s.R_FS * x_S + s.p_FS), 1e-12) << c->link;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(cm.proxies().size()));  // every proxy comes from a shape
}

TEST(Collision, PairsAreEveryTwoProxiesFarEnoughApartInTheTree) {
  const RobotModel& m = duet_model();
  const CollisionSpec spec = test::self_collision_spec();
  const CollisionModel& cm = duet_collision_model();
  // the tree as an undirected graph of link names, distances by breadth-first search
  std::map<std::string, std::set<std::string>> adj;
  for (const RobotModel::Frame& f : m.frames()) {
    if (f.parent < 0) continue;
    adj[f.name].insert(m.frames()[f.parent].name);
    adj[m.frames()[f.parent].name].insert(f.name);
  }
  const auto hops = [&](const std::string& a, const std::string& b) {
    std::map<std::string, int> dist{{a, 0}};
    std::vector<std::string> frontier{a};
    while (!frontier.empty() && !dist.count(b)) {
      std::vector<std::string> next;
      for (const auto& x : frontier)
        for (const auto& y : adj[x])
          if (dist.emplace(y, dist[x] + 1).second) next.push_back(y);
      frontier = next;
    }
    return dist.at(b);
  };
  std::set<std::pair<int, int>> expected;
  const int n = static_cast<int>(cm.proxies().size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (hops(cm.proxies()[a].link, cm.proxies()[b].link) >= spec.min_chain_distance) expected.emplace(a, b);
  for (const auto& [x, y] : spec.exclude)
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if ((cm.proxies()[a].link == x && cm.proxies()[b].link == y) ||
            (cm.proxies()[a].link == y && cm.proxies()[b].link == x))
          expected.erase({a, b});
  std::set<std::pair<int, int>> got;
  for (const Pair& p : cm.pairs()) got.emplace(p.a, p.b);
  EXPECT_EQ(got, expected);
  EXPECT_GT(got.size(), 50u);
  // the forearms against each other and a hand against the chest are among them
  const auto has = [&](const std::string& x, const std::string& y) {
    for (std::size_t k = 0; k < cm.pairs().size(); ++k)
      if (cm.pair_name(static_cast<int>(k)) == x + "/" + y || cm.pair_name(static_cast<int>(k)) == y + "/" + x)
        return true;
    return false;
  };
  EXPECT_TRUE(has("r_forearm", "l_forearm"));
  EXPECT_TRUE(has("r_hand", "chest"));
  EXPECT_FALSE(has("r_forearm", "r_hand"));  // two joints apart
}

// d of every pair at q
std::vector<double> distances(const VectorXd& q) {
  const RobotModel& m = duet_model();
  RobotData data(m);
  CollisionData cd(duet_collision_model(), m.nv());
  forward_kinematics(m, data, q, VectorXd::Zero(m.nv()));
  compute(duet_collision_model(), m, data, cd);
  std::vector<double> d;
  for (const PairDistance& p : cd.pairs) d.push_back(p.d);
  return d;
}

TEST(Collision, DistanceJacobianMatchesCentralDifferences) {
  const RobotModel& m = duet_model();
  const CollisionModel& cm = duet_collision_model();
  RobotData data(m);
  CollisionData cd(cm, m.nv());
  test::Random rnd(11);
  const double h = 1e-6;
  int checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd q = rnd.q(m);
    forward_kinematics(m, data, q, VectorXd::Zero(m.nv()));
    compute(cm, m, data, cd);
    Eigen::MatrixXd fd(cm.pairs().size(), m.nv());
    for (int i = 0; i < m.nv(); ++i) {
      VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const std::vector<double> dp = distances(qp), dm = distances(qm);
      for (std::size_t k = 0; k < dp.size(); ++k) fd(static_cast<Eigen::Index>(k), i) = (dp[k] - dm[k]) / (2.0 * h);
    }
    Eigen::RowVectorXd row(m.nv());
    for (int k = 0; k < static_cast<int>(cm.pairs().size()); ++k) {
      if (cd.pairs[k].axis_gap < 1e-3) continue;  // crossing axes: d is not differentiable there
      jacobian(cm, m, data, cd, k, row);
      SCOPED_TRACE(cm.pair_name(k));
      // 1e-6 relative; the floor is the differences' round-off for the pairs whose distance does not
      // depend on q (the upper arm's elbow ball against the wrist of the same arm)
      EXPECT_LE((row - fd.row(k)).norm(), 1e-6 * row.norm() + 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(Collision, DistanceRateAndDriftMatchCentralDifferencesAlongTheVelocity) {
  // along q(τ) = q + q̇τ (q̈ = 0): ḋ = d'(0), drift = d''(0)
  const RobotModel& m = duet_model();
  const CollisionModel& cm = duet_collision_model();
  RobotData data(m);
  CollisionData cd(cm, m.nv());
  test::Random rnd(5);
  Eigen::RowVectorXd row(m.nv());
  int checked = 0, total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 1.5);
    forward_kinematics(m, data, q, qd);
    compute(cm, m, data, cd);
    const auto second = [&](double h, int k) {
      return (distances(q + h * qd)[k] - 2.0 * distances(q)[k] + distances(q - h * qd)[k]) / (h * h);
    };
    for (int k = 0; k < static_cast<int>(cm.pairs().size()); ++k) {
      if (cd.pairs[k].axis_gap < 1e-3) continue;
      ++total;
      const DistanceRates r = jacobian(cm, m, data, cd, k, row);
      const double h = 1e-4;
      const double d1 = (distances(q + h * qd)[k] - distances(q - h * qd)[k]) / (2.0 * h);
      SCOPED_TRACE(cm.pair_name(k));
      EXPECT_NEAR(r.d_dot, d1, 1e-7 * (1.0 + std::abs(d1)));
      EXPECT_NEAR(r.d_dot, row.dot(qd), 1e-12 * (1.0 + std::abs(d1)));
      // the second difference is only a reference where d is twice differentiable over ±2h: a closest
      // point reaching a segment's end in between changes d̈ (two step sizes disagree there)
      const double f1 = second(h, k), f2 = second(2.0 * h, k);
      if (std::abs(f1 - f2) > 1e-4 * (1.0 + std::abs(f1))) continue;
      EXPECT_NEAR(r.drift, f1, 1e-5 * (1.0 + std::abs(f1)));
      ++checked;
    }
  }
  EXPECT_GT(checked, 9 * total / 10);
}

TEST(Collision, DamperKeepsDoubleIntegratorAboveTheSafetyDistance) {
  // a 1-D double integrator x (a pair's distance) driven towards and through d_s by a PD command
  // with random set points below d_s, its acceleration held over each step (zero-order hold) and
  // cut from below by the self-collision rows' bound (the one-sided damper with the position
  // look-ahead, self_collision_bound), for 10^5 steps
  const double d_s = 0.02, omega_n = 20.0, xi = 1.0, dt = 1e-3;
  test::Random rnd(1);
  double x = 0.06, xd = -2.0, target = -0.1;  // entering the influence zone at 2 m/s
  double x_min = x;
  int bound_active = 0;
  for (int k = 0; k < 100000; ++k) {
    if (k % 500 == 0) target = rnd.uniform(-0.2, 0.15);
    const double cmd = 400.0 * (target - x) - 40.0 * xd + rnd.uniform(-50.0, 50.0);
    const double lower = ik::self_collision_bound(x, xd, d_s, omega_n, xi, true, dt);
    const double xdd = std::max(cmd, lower);
    bound_active += cmd < lower;
    x += xd * dt + 0.5 * xdd * dt * dt;
    xd += xdd * dt;
    x_min = std::min(x_min, x);
    ASSERT_GE(x, d_s - 1e-12) << "step " << k;
  }
  EXPECT_GT(bound_active, 10000);  // the bound did the work, often
  EXPECT_LT(x_min, d_s + 1e-4);    // and the integrator came right up to d_s
  // the damper alone, from the same start (outside its invariant set, 2 m/s > λ(d_i − d_s) = 0.8 m/s),
  // overshoots below d_s: the look-ahead rows are what keep it above
  x = 0.06;
  xd = -2.0;
  double x_min_plain = x;
  for (int k = 0; k < 1000; ++k) {
    const double xdd = ik::self_collision_bound(x, xd, d_s, omega_n, xi, false, dt);
    x += xd * dt + 0.5 * xdd * dt * dt;
    xd += xdd * dt;
    x_min_plain = std::min(x_min_plain, x);
  }
  EXPECT_LT(x_min_plain, d_s - 1e-2);
}

}  // namespace
}  // namespace duet::collision
