// The per-cycle algorithms allocate nothing once RobotData is sized (STYLE habit 5). The test
// binary interposes malloc (glibc's __libc_malloc behind it), so that Eigen's allocations inside
// the compiled library count as well as operator new.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "duet/robot_model.hpp"
#include "rbd_test_util.hpp"

#include "malloc_counter.hpp"
using duet::test::g_allocations;
using duet::test::g_counting;

namespace duet {
namespace {

TEST(NoAllocation, ControlCycleCallsAllocateNothing) {
  if (!DUET_COUNT_MALLOC) GTEST_SKIP() << "malloc is not counted under the sanitizers";
  const RobotModel m = test::tree_model();
  RobotData data(m);
  test::RandomState rs(31);
  const VectorXd q = rs.q(m), v = rs.vec(m.nv()), a = rs.vec(m.nv());
  const int r_ee = m.frame_id("r_ee"), l_ee = m.frame_id("l_ee");
  Matrix6Xd J(6, m.nv());
  Eigen::Matrix<double, 12, Eigen::Dynamic> J_both(12, m.nv());
  Vector6d sink = Vector6d::Zero();

  // the canary: the counter sees an allocation made inside the library-side malloc
  g_allocations = 0;
  g_counting = true;
  VectorXd canary(100);
  g_counting = false;
  ASSERT_GE(g_allocations.load(), 1);
  canary.setZero();

  g_allocations = 0;
  g_counting = true;
  for (int cycle = 0; cycle < 3; ++cycle) {
    forward_kinematics(m, data, q, v);
    crba(m, data, q);
    nonlinear_effects(m, data, q, v);
    rnea(m, data, q, v, a);
    sink.head<3>() += frame_pose(m, data, r_ee).translation();
    frame_jacobian(m, data, r_ee, J);
    frame_jacobian(m, data, l_ee, J_both.bottomRows<6>());
    sink += frame_velocity(m, data, l_ee) + frame_acceleration_bias(m, data, r_ee);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(sink.allFinite());
}

}  // namespace
}  // namespace duet
