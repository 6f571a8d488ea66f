// The self-collision block (self_collision.hpp) in the IK: its rows are the distance Jacobians of
// the closest pairs with the one-sided damper's bound, the solution obeys them, and a reference
// driven into the chest never comes closer than d_s (while without the block it goes through).
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <memory>

#include "duet/collision.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "duet/ik/constraints.hpp"
#include "duet/ik/self_collision.hpp"
#include "ik_test_util.hpp"

namespace duet::ik {
namespace {

using test::duet_collision_model;
using test::duet_model;

ConstraintBlocks self_collision_blocks(int max_pairs) {
  ConstraintBlocks b;
  b.push_back(std::make_unique<SelfCollisionBlock>(duet_model(), duet_collision_model(), max_pairs));
  return b;
}

// the right hand's target moved from home into the chest over 1.5 s, the left hand held at home
HandTargets into_the_chest(const BimanualIK& ik, const Isometry3d& X_home_A, const Isometry3d& X_home_B, double t) {
  const RobotModel& m = ik.model();
  RobotData data(m);
  forward_kinematics(m, data, VectorXd::Zero(m.nv()), VectorXd::Zero(m.nv()));
  const Vector3d p_chest = frame_pose(m, data, m.frame_id("chest")) * Vector3d(0.0, 0.0, 0.28);
  const double a = std::min(1.0, t / 1.5);
  HandTargets h;
  h.X_des_primary = X_home_A;
  h.X_des_primary.translation() = (1.0 - a) * X_home_A.translation() + a * p_chest;
  h.V_des_primary.head<3>() = t < 1.5 ? Vector3d((p_chest - X_home_A.translation()) / 1.5) : Vector3d::Zero();
  h.X_des_secondary = X_home_B;
  return h;
}

IKSettings task_settings(bool self_collision) {
  IKSettings s;
  s.mode = Mode::Task;
  s.bimanual = false;
  s.self_collision.enabled = self_collision;
  return s;
}

TEST(SelfCollision, RowsAreTheDampedDistanceJacobiansOfTheClosestPairs) {
  const RobotModel& m = duet_model();
  const collision::CollisionModel& cm = duet_collision_model();
  IKSettings s = task_settings(true);
  s.self_collision.influence_distance = 0.3;  // many pairs inside: more than the rows
  BimanualIK ik(m, s, self_collision_blocks(6));
  ik.reset(test::home_q());
  const Isometry3d X_A = ik.X_ref_primary(), X_B = ik.X_ref_secondary();
  for (int k = 0; k < 300; ++k) ik.step(into_the_chest(ik, X_A, X_B, k * 1e-3));
  // the state the next step's rows are built at, and the rows written by that step
  const VectorXd q = ik.q_ref(), qd = ik.qd_ref();
  ik.step(into_the_chest(ik, X_A, X_B, 0.3));
  const auto& block = dynamic_cast<const SelfCollisionBlock&>(*ik.blocks().back());
  const BlockPlace& place = ik.layout().places().back();
  ASSERT_EQ(place.size, 6);
  EXPECT_EQ(place.slack, -1);  // hard rows

  RobotData data(m);
  collision::CollisionData cd(cm, m.nv());
  forward_kinematics(m, data, q, qd);
  collision::compute(cm, m, data, cd);
  std::vector<int> order;
  for (int k = 0; k < static_cast<int>(cm.pairs().size()); ++k)
    if (cd.pairs[k].d < 0.3) order.push_back(k);
  ASSERT_GT(order.size(), 6u);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return cd.pairs[a].d < cd.pairs[b].d; });
  EXPECT_EQ(ik.report().self_collision_rows, 6);
  EXPECT_EQ(ik.report().self_collision_unrowed, static_cast<int>(order.size()) - 6);
  EXPECT_DOUBLE_EQ(ik.report().self_collision_min_distance, cd.pairs[order[0]].d);
  Eigen::RowVectorXd row(m.nv());
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    const int k = order[i];
    EXPECT_EQ(block.row_pairs()[i], k);
    const collision::DistanceRates r = collision::jacobian(cm, m, data, cd, k, row);
    // the one-sided damper (5)-(6) and the position look-ahead on d ≥ d_s + the rows' 1 µm margin
    const double d_s = 0.02 + 1e-6, d = cd.pairs[k].d, w2 = 400.0, c = 40.0;
    const DamperBounds b{std::max(w2 * (d_s - d) - c * r.d_dot, 2.0 * (d_s - d - r.d_dot * 1e-3) / 1e-6), inf};
    EXPECT_LT((ik.problem().C.row(place.offset + i) - row).norm(), 1e-12);
    EXPECT_NEAR(ik.problem().l[place.offset + i], b.lower - r.drift, 1e-9);
    EXPECT_EQ(ik.problem().u[place.offset + i], inf);
    // the solution obeys the row
    EXPECT_GE(row.dot(ik.qdd_ref()), b.lower - r.drift - 1e-8);
  }
}

// the smallest pair distance at q
double min_distance(const VectorXd& q) {
  const RobotModel& m = duet_model();
  RobotData data(m);
  collision::CollisionData cd(duet_collision_model(), m.nv());
  forward_kinematics(m, data, q, VectorXd::Zero(m.nv()));
  collision::compute(duet_collision_model(), m, data, cd);
  return cd.min_distance();
}

TEST(SelfCollision, ReferenceDrivenIntoTheChestNeverComesCloserThanTheSafetyDistance) {
  const RobotModel& m = duet_model();
  double d_min[2] = {1.0, 1.0};
  for (const bool on : {false, true}) {
    BimanualIK ik(m, task_settings(on), on ? self_collision_blocks(8) : ConstraintBlocks{});
    ik.reset(test::home_q());
    const Isometry3d X_A = ik.X_ref_primary(), X_B = ik.X_ref_secondary();
    for (int k = 0; k < 3000; ++k) {
      const CycleReport& r = ik.step(into_the_chest(ik, X_A, X_B, k * 1e-3));
      ASSERT_NE(r.outcome, CycleOutcome::Held);
      d_min[on] = std::min(d_min[on], min_distance(ik.q_ref()));
    }
  }
  EXPECT_LT(d_min[0], 0.0);           // without the rows the hand goes into the chest
  EXPECT_GE(d_min[1], 0.02);          // with them no sample comes closer than d_s
  EXPECT_LT(d_min[1], 0.02 + 2e-3);   // and the hand does come up to it
}

TEST(SelfCollision, WhenTheBandConflictsWithTheRowsTheBandRelaxes) {
  // d_i = 0.1 m: the band pulls the hands together fast, and with the default 0.06 m the damper starts
  // braking too late for the T-N rows (59 cycles find no solution and hold, docs/self_collision.md)
  const double D_I = 0.1;
  // a relative target with both hands at one place: the band would close them onto each other, the
  // rows keep the hands' proxies d_s apart; the least-violation QP gives the band its slack
  const RobotModel& m = duet_model();
  const collision::CollisionModel& cm = duet_collision_model();
  int hands = -1;
  for (int k = 0; k < static_cast<int>(cm.pairs().size()); ++k)
    if (cm.pair_name(k) == "r_hand/l_hand") hands = k;
  ASSERT_GE(hands, 0);
  double d_min[2] = {1.0, 1.0};
  int relaxed[2] = {0, 0}, held[2] = {0, 0};
  double last_margin[2] = {0.0, 0.0};
  for (const bool on : {false, true}) {
    IKSettings s;
    s.self_collision.enabled = on;
    s.self_collision.influence_distance = D_I;
    BimanualIK ik(m, s, on ? self_collision_blocks(8) : ConstraintBlocks{});
    ik.reset(test::home_q());
    HandTargets h;
    h.X_des_primary = ik.X_ref_primary();
    Isometry3d T = ik.relative_target();
    T.translation().setZero();  // the hands' frames at one point, the palms as at home
    ik.set_relative_target(T);
    RobotData data(m);
    collision::CollisionData cd(cm, m.nv());
    for (int k = 0; k < 3000; ++k) {
      const CycleReport& r = ik.step(h);
      relaxed[on] += r.outcome == CycleOutcome::Relaxed;
      held[on] += r.outcome == CycleOutcome::Held;
      forward_kinematics(m, data, ik.q_ref(), ik.qd_ref());
      collision::compute(cm, m, data, cd);
      d_min[on] = std::min(d_min[on], cd.pairs[hands].d);
    }
    last_margin[on] = ik.margin().minCoeff();
  }
  EXPECT_LT(d_min[0], 0.0);  // without the rows the hands go into each other
  EXPECT_GE(d_min[1], 0.02);
  EXPECT_GT(relaxed[1], 100);  // the band gave way, cycle after cycle
  EXPECT_EQ(held[1], 0);
  EXPECT_LT(last_margin[1], -0.01);  // and stays violated: the rows win
  EXPECT_GT(last_margin[0], last_margin[1]);
}

}  // namespace
}  // namespace duet::ik
