// The balance rows (balance.hpp): the support polygon's checks, and each row against the centre of
// pressure computed from the base wrench, p = (−N_y, N_x) / F_z, for random states and q̈.
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include "duet/ik/balance.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "ik_test_util.hpp"

namespace duet::ik {
namespace {

using test::duet_model;
using Polygon = Eigen::Matrix<double, 2, 4>;

Polygon polygon(std::initializer_list<double> xy) {
  Polygon p;
  std::copy(xy.begin(), xy.end(), p.data());
  return p;
}

TEST(SupportPolygon, ConvexCounterClockwiseWithRoomForTheMargin) {
  const Polygon diamond = IKSettings{}.balance.support;  // duet's casters and wheels
  EXPECT_EQ(support_polygon_error(diamond, 0.0), "");
  EXPECT_EQ(support_polygon_error(diamond, 0.1), "");
  // a triangle: one vertex given twice
  EXPECT_EQ(support_polygon_error(polygon({0.22, 0, 0, 0.275, 0, -0.275, 0, -0.275}), 0.05), "");
  // clockwise, or a bow tie
  EXPECT_NE(support_polygon_error(polygon({0.22, 0, 0, -0.275, -0.22, 0, 0, 0.275}), 0.0).find("counter-clockwise"),
            std::string::npos);
  EXPECT_NE(support_polygon_error(polygon({0.22, 0, -0.22, 0, 0, 0.275, 0, -0.275}), 0.0).find("counter-clockwise"),
            std::string::npos);
  // the diamond's inscribed circle has a radius of 0.22 · 0.275 / √(0.22² + 0.275²) = 0.172 m
  EXPECT_EQ(support_polygon_error(diamond, 0.17), "");
  EXPECT_NE(support_polygon_error(diamond, 0.18).find("too small"), std::string::npos);
  EXPECT_NE(support_polygon_error(polygon({0.2, 0, 0, 0.2, 0, 0.2, 0.2, 0}), 0.0).find("three"), std::string::npos);
}

TEST(BalanceRows, EachRowIsTheCentreOfPressureAgainstItsEdge) {
  // (u_k − C_k q̈) / F_z = (n_k · v_k − margin) − n_k · p(q̈): a row holds exactly when the centre of
  // pressure of A q̈ + b is inside its edge moved in by the margin
  const RobotModel& m = duet_model();
  const int n = m.nv();
  RobotData data(m);
  IKSettings settings;
  settings.balance.enabled = true;
  settings.balance.margin = 0.03;
  settings.torque_speed = false;  // no T-N block before it: the block runs the dynamics itself
  BalanceBlock block(m);
  block.configure(settings);
  const RelativePoseKinematics kin(m, m.frame_id(settings.frame_primary), m.frame_id(settings.frame_secondary));
  qp::Problem p(n, 4);
  const BlockPlace place{BlockKind::Rows, 0, 4, -1};
  test::Random rnd(31);
  Matrix6Xd A(6, n);
  Vector6d b;
  RobotData scratch(m);
  int inside = 0, outside = 0;
  for (int sample = 0; sample < 200; ++sample) {
    const VectorXd q = rnd.q(m), qd = rnd.vector(n, 0.5), qdd = rnd.vector(n, 20.0);
    const CycleState state{m, data, q, qd, kin, settings};
    CycleReport report;
    block.compute(state, BlockSlice(p, place), report);
    base_wrench(m, scratch, q, qd, A, b);
    const Vector6d f = A * qdd + b;
    ASSERT_GT(f[2], 0.0);  // the ground pushes up
    const Eigen::Vector2d cop(-f[4] / f[2], f[3] / f[2]);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d nk = block.normals().col(k);
      EXPECT_NEAR(nk.norm(), 1.0, 1e-15);
      const double inside_by = block.offsets()[k] - nk.dot(cop);
      EXPECT_NEAR((p.u[k] - p.C.row(k).dot(qdd)) / f[2], inside_by, 1e-9);
      EXPECT_EQ(p.l[k], -std::numeric_limits<double>::infinity());
      (inside_by >= 0.0 ? inside : outside) += 1;
    }
  }
  EXPECT_GT(inside, 100);  // the draws reach both sides of the edges
  EXPECT_GT(outside, 100);
}

TEST(BalanceRows, InTheIkTheyAreTheRowsOfTheCyclesState) {
  // in the IK the block reads the dynamics the T-N block left on the cycle's data; its rows are those
  // of the block alone at the same reference state, which runs the dynamics itself (T-N off)
  const RobotModel& m = duet_model();
  IKSettings settings;
  settings.balance.enabled = true;
  ConstraintBlocks blocks;
  blocks.push_back(std::make_unique<BalanceBlock>(m));
  BimanualIK ik(m, settings, std::move(blocks));
  ik.reset(test::home_q());
  HandTargets h;
  h.X_des_primary = ik.X_ref_primary();
  h.X_des_primary.translation() += Vector3d(0.2, 0.0, -0.1);
  for (int k = 0; k < 50; ++k) ik.step(h);  // under way: q̇_ref ≠ 0
  const VectorXd q = ik.q_ref(), qd = ik.qd_ref();
  ik.step(h);
  const BlockPlace& place = ik.layout().places().back();
  ASSERT_EQ(ik.blocks().back()->name(), "balance");
  const qp::Problem& p = ik.problem();

  IKSettings alone = settings;
  alone.torque_speed = false;
  BalanceBlock block(m);
  block.configure(alone);
  RobotData data(m);
  const RelativePoseKinematics kin(m, m.frame_id(settings.frame_primary), m.frame_id(settings.frame_secondary));
  forward_kinematics(m, data, q, qd);
  qp::Problem own(m.nv(), 4);
  CycleReport report;
  block.compute(CycleState{m, data, q, qd, kin, alone}, BlockSlice(own, BlockPlace{BlockKind::Rows, 0, 4, -1}), report);
  EXPECT_LT((p.C.middleRows(place.offset, 4) - own.C).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((p.u.segment(place.offset, 4) - own.u).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(qd.norm(), 0.01);
}

}  // namespace
}  // namespace duet::ik
