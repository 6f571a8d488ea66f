// The T-N curve of SPEC §1 (core/include/duet/actuator.hpp), checked against values worked out by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "duet/actuator.hpp"

namespace duet {
namespace {

// τ_max = 80 N·m, q̇_max = 4 rad/s, c = 0.5: flat up to 2 rad/s, then 80·(4 − q̇)/2
const TorqueSpeedCurve kCurve{80.0, 4.0, 0.5};

TEST(TorqueSpeedCurve, HighSideIsFlatUpToTheKnee) {
  EXPECT_DOUBLE_EQ(kCurve.tau_high(0.0), 80.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_high(1.0), 80.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_high(2.0), 80.0);  // q̇ = c·q̇_max
  EXPECT_DOUBLE_EQ(kCurve.tau_high(-3.9), 80.0);  // moving against the torque: full torque
  EXPECT_DOUBLE_EQ(kCurve.tau_high(-100.0), 80.0);
}

TEST(TorqueSpeedCurve, HighSideFallsLinearlyToZeroAtTheSpeedLimit) {
  EXPECT_DOUBLE_EQ(kCurve.tau_high(3.0), 40.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_high(2.5), 60.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_high(3.5), 20.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_high(4.0), 0.0);   // q̇ = q̇_max
  EXPECT_DOUBLE_EQ(kCurve.tau_high(4.5), 0.0);   // beyond
  EXPECT_DOUBLE_EQ(kCurve.tau_high(50.0), 0.0);
  // continuous at the knee: approach from above
  EXPECT_NEAR(kCurve.tau_high(2.0 + 1e-9), 80.0, 1e-6);
}

TEST(TorqueSpeedCurve, LowSideMirrorsTheHighSide) {
  for (double qd : {-5.0, -4.0, -3.0, -2.0, -1.0, 0.0, 1.0, 2.5, 3.0, 4.0, 6.0}) {
    EXPECT_DOUBLE_EQ(kCurve.tau_low(qd), -kCurve.tau_high(-qd)) << "q̇ = " << qd;
  }
  EXPECT_DOUBLE_EQ(kCurve.tau_low(0.0), -80.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_low(-2.0), -80.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_low(-3.0), -40.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_low(-4.0), 0.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_low(-7.0), 0.0);
  EXPECT_DOUBLE_EQ(kCurve.tau_low(3.0), -80.0);  // braking a joint that moves forward: full torque
}

TEST(TorqueSpeedCurve, SaturateClampsIntoTheBand) {
  EXPECT_DOUBLE_EQ(kCurve.saturate(10.0, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(kCurve.saturate(500.0, 0.0), 80.0);
  EXPECT_DOUBLE_EQ(kCurve.saturate(-500.0, 0.0), -80.0);
  EXPECT_DOUBLE_EQ(kCurve.saturate(500.0, 3.0), 40.0);
  EXPECT_DOUBLE_EQ(kCurve.saturate(-500.0, 3.0), -80.0);
  EXPECT_DOUBLE_EQ(kCurve.saturate(500.0, 5.0), 0.0);  // too fast: no more driving torque
  EXPECT_DOUBLE_EQ(kCurve.saturate(-30.0, 5.0), -30.0);  // but braking is allowed
}

TEST(TorqueSpeedCurve, KneeFollowsTheJointsOwnC) {
  const TorqueSpeedCurve curve{10.0, 2.0, 0.2};  // knee at 0.4 rad/s
  EXPECT_DOUBLE_EQ(curve.tau_high(0.4), 10.0);
  EXPECT_DOUBLE_EQ(curve.tau_high(1.2), 5.0);
  EXPECT_DOUBLE_EQ(curve.tau_high(2.0), 0.0);
  EXPECT_DOUBLE_EQ(curve.tau_low(-1.2), -5.0);
}

TEST(TorqueSpeedCurve, VectorLimitsEqualTheScalarCurve) {
  VectorXd tau_max(4), qd_max(4), c(4), qd(4), lo(4), hi(4);
  tau_max << 80, 15, 2, 40;
  qd_max << 4, 4, 5, 0.1;
  c << 0.5, 0.5, 0.3, 0.5;
  qd << 3.0, -3.5, 1.0, 0.2;
  torque_limits(tau_max, qd_max, c, qd, lo, hi);
  for (int i = 0; i < 4; ++i) {
    const TorqueSpeedCurve curve{tau_max[i], qd_max[i], c[i]};
    EXPECT_DOUBLE_EQ(lo[i], curve.tau_low(qd[i]));
    EXPECT_DOUBLE_EQ(hi[i], curve.tau_high(qd[i]));
  }
  EXPECT_DOUBLE_EQ(hi[0], 40.0);
  EXPECT_DOUBLE_EQ(lo[1], -3.75);  // −15·(4 − 3.5)/(4 − 2)
  EXPECT_DOUBLE_EQ(hi[3], 0.0);
}

}  // namespace
}  // namespace duet
