// The constraint blocks: the damper (5)-(6) on a 1-D double integrator under a zero-order hold, the
// look-ahead's neutrality far from the bounds, T-N rows (34)-(35) against RNEA, the virtual spring
// (23)-(25).
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include "duet/actuator.hpp"
#include "duet/ik/constraints.hpp"
#include "ik_test_util.hpp"

namespace duet::ik {
namespace {

using test::duet_model;

TEST(Damper, KeepsDoubleIntegratorInBand) {
  // x started anywhere in [x_low, x_high] with any velocity of the damper's invariant set; at every
  // step ẍ is drawn inside the damper's bounds (a third of the draws at either extreme, the worst
  // case) and held over Δt, as the IK's integrator does: x += ẋΔt + ½ẍΔt², ẋ += ẍΔt
  test::Random rnd(21);
  const double dt = 1e-3, x_low = -0.015, x_high = 0.015;
  for (const double xi : {1.0, 1.5}) {
    for (const double omega_n : {20.0, 100.0}) {
      double worst_outside = 0.0;
      for (int trial = 0; trial < 10; ++trial) {
        double x = rnd.uniform(x_low, x_high);
        const DamperBounds v = damper_admissible_velocity(x, x_low, x_high, omega_n, xi);
        double xd = rnd.uniform(v.lower, v.upper);
        if (trial == 0) xd = v.upper;  // on the edge of the invariant set
        if (trial == 1) xd = v.lower;
        for (int k = 0; k < 100000; ++k) {
          const DamperBounds b = damper_bounds(x, xd, x_low, x_high, omega_n, xi);
          ASSERT_LE(b.lower, b.upper);
          const double u = rnd.uniform(0.0, 3.0);
          const double xdd = u < 1.0 ? b.lower : u < 2.0 ? b.upper : rnd.uniform(b.lower, b.upper);
          x += xd * dt + 0.5 * xdd * dt * dt;
          xd += xdd * dt;
          worst_outside = std::max({worst_outside, x - x_high, x_low - x});
        }
      }
      EXPECT_LE(worst_outside, 0.0) << "omega_n " << omega_n << " xi " << xi;
    }
  }
}

TEST(Damper, EscapesWithAVelocityOutsideTheInvariantSet) {
  // the invariant set is tight: 20% faster towards the bound than it allows, the damper overshoots
  const double dt = 1e-3, omega_n = 20.0, xi = 1.0;
  double x = 0.0, xd = 1.2 * damper_admissible_velocity(x, -0.015, 0.015, omega_n, xi).upper, peak = x;
  for (int k = 0; k < 2000; ++k) {
    const double xdd = damper_bounds(x, xd, -0.015, 0.015, omega_n, xi).upper;
    x += xd * dt + 0.5 * xdd * dt * dt;
    xd += xdd * dt;
    peak = std::max(peak, x);
  }
  EXPECT_GT(peak, 0.015);
}

TEST(Damper, LookaheadDoesNotBindFarFromBounds) {
  // for states inside the invariant set and more than a millimetre from the bounds, the look-ahead
  // interval contains the damper's: the intersection is the damper's, bit for bit
  test::Random rnd(22);
  const double dt = 1e-3, omega_n = 20.0, xi = 1.0, lo = -0.015, hi = 0.015;
  for (int k = 0; k < 100000; ++k) {
    const double x = rnd.uniform(lo + 1e-3, hi - 1e-3);
    const DamperBounds v = damper_admissible_velocity(x, lo, hi, omega_n, xi);
    const double xd = rnd.uniform(v.lower, v.upper);
    const DamperBounds b = damper_bounds(x, xd, lo, hi, omega_n, xi);
    const DamperBounds la = lookahead_bounds(x, xd, lo, hi, dt);
    ASSERT_LE(la.lower, b.lower);
    ASSERT_GE(la.upper, b.upper);
  }
}

TEST(Damper, InvariantSetRowNeverBindsInsideTheSet) {
  // anywhere inside the damper's invariant set (even at the bounds) the invariant-set look-ahead
  // interval contains the damper's: the row only acts once the state has been pushed out of the set
  test::Random rnd(25);
  const double dt = 1e-3, lo = -0.015, hi = 0.015;
  for (const double xi : {1.0, 1.5}) {
    const double omega_n = 20.0, lambda = damper_slow_root(omega_n, xi);
    for (int k = 0; k < 100000; ++k) {
      const double x = rnd.uniform(lo, hi);
      const DamperBounds v = damper_admissible_velocity(x, lo, hi, omega_n, xi);
      const double xd = rnd.uniform(v.lower, v.upper);
      const DamperBounds b = damper_bounds(x, xd, lo, hi, omega_n, xi);
      const DamperBounds inv = invariant_set_bounds(x, xd, lo, hi, lambda, dt);
      ASSERT_LE(inv.lower, b.lower + 1e-9);
      ASSERT_GE(inv.upper, b.upper - 1e-9);
    }
  }
}

TEST(Damper, SlowRootIsTheSlowPoleOfTheClosedLoop) {
  for (const double xi : {1.0, 1.2, 3.0}) {
    const double w = 20.0, lambda = damper_slow_root(w, xi);
    EXPECT_NEAR(lambda * lambda - 2 * xi * w * lambda + w * w, 0.0, 1e-9);  // s = −λ solves s² + 2ξωs + ω²
    EXPECT_LE(lambda, w * xi + 1e-12);
  }
}

// the damper about the limits, moved inward by the margin (0: the limits themselves)
TEST(JointLimits, BoundsAreTheDamperOfEquations32And33) {
  const RobotModel& m = duet_model();
  test::Random rnd(23);
  JointLimitBounds jl(m.q_low(), m.q_high());
  jl.lookahead = false;
  for (const double margin : {0.0, 0.002}) {
    jl.margin = margin;
    const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 1.0);
    jl.compute(q, qd);
    const double w = jl.omega_n, xi = jl.xi;
    const VectorXd lower = w * w * (m.q_low().array() + margin - q.array()).matrix() - 2 * xi * w * qd;
    const VectorXd upper = w * w * (m.q_high().array() - margin - q.array()).matrix() - 2 * xi * w * qd;
    EXPECT_LT((jl.lower() - lower).cwiseAbs().maxCoeff(), 1e-12) << margin;
    EXPECT_LT((jl.upper() - upper).cwiseAbs().maxCoeff(), 1e-12) << margin;
  }
}

// the speed bound: q̈ keeps the next sample's speed q̇ + q̈Δt within ±q̇_limit, intersected with the
// damper; where the two do not meet the damper (the position limit) wins
TEST(JointLimits, SpeedBoundKeepsTheNextSampleWithinTheLimit) {
  const RobotModel& m = duet_model();
  test::Random rnd(25);
  JointLimitBounds jl(m.q_low(), m.q_high());
  jl.lookahead = false;
  jl.qd_limit = 0.85 * m.qd_max();
  int binding = 0, damper_wins = 0;
  for (int sample = 0; sample < 50; ++sample) {
    const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 4.0);
    jl.compute(q, qd);
    const double w = jl.omega_n, xi = jl.xi, dt = jl.dt;
    for (int i = 0; i < m.nv(); ++i) {
      const double d_lo = w * w * (m.q_low()[i] - q[i]) - 2 * xi * w * qd[i];
      const double d_hi = w * w * (m.q_high()[i] - q[i]) - 2 * xi * w * qd[i];
      const double v_lo = (-jl.qd_limit[i] - qd[i]) / dt, v_hi = (jl.qd_limit[i] - qd[i]) / dt;
      const double lo = std::max(d_lo, v_lo), hi = std::min(d_hi, v_hi);
      if (lo <= hi) {
        EXPECT_DOUBLE_EQ(jl.lower()[i], lo) << i;
        EXPECT_DOUBLE_EQ(jl.upper()[i], hi) << i;
        // at either bound the next speed is within the limit
        EXPECT_LE(std::abs(qd[i] + jl.upper()[i] * dt), std::max(std::abs(qd[i]), jl.qd_limit[i]) + 1e-12);
        EXPECT_LE(std::abs(qd[i] + jl.lower()[i] * dt), std::max(std::abs(qd[i]), jl.qd_limit[i]) + 1e-12);
        binding += (v_lo > d_lo) || (v_hi < d_hi);
      } else {
        EXPECT_DOUBLE_EQ(jl.lower()[i], d_lo) << i;
        EXPECT_DOUBLE_EQ(jl.upper()[i], d_hi) << i;
        ++damper_wins;
      }
    }
  }
  EXPECT_GT(binding, 50);  // the speed bound did bind on many joints
  EXPECT_GE(damper_wins, 0);
  // off: the damper alone
  jl.qd_limit.resize(0);
  const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 4.0);
  jl.compute(q, qd);
  const VectorXd lower = jl.omega_n * jl.omega_n * (m.q_low() - q) - 2 * jl.xi * jl.omega_n * qd;
  EXPECT_LT((jl.lower() - lower).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TorqueSpeed, RowsReproduceInverseDynamics) {
  // A q̈ + h = τ from core's RNEA, and the bounds are the T-N curve shifted by h
  const RobotModel& m = duet_model();
  RobotData data(m), rnea_data(m);
  test::Random rnd(24);
  TorqueSpeedRows tn(m.tau_max(), m.qd_max(), VectorXd::Constant(m.nv(), 0.5));
  double worst = 0.0, worst_bounds = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = rnd.q(m), qd = rnd.vector(m.nv(), 3.0), qdd = rnd.vector(m.nv(), 10.0);
    crba(m, data, q);
    nonlinear_effects(m, data, q, qd);
    tn.compute(data.M, data.h, qd);
    rnea(m, rnea_data, q, qd, qdd);
    const VectorXd tau = tn.A() * qdd + data.h;
    worst = std::max(worst, (tau - rnea_data.tau).cwiseAbs().maxCoeff() / std::max(1.0, rnea_data.tau.norm()));
    for (int i = 0; i < m.nv(); ++i) {
      const TorqueSpeedCurve curve{m.tau_max()[i], m.qd_max()[i], 0.5};
      worst_bounds = std::max(worst_bounds, std::abs(tn.lower()[i] + data.h[i] - curve.tau_low(qd[i])));
      worst_bounds = std::max(worst_bounds, std::abs(tn.upper()[i] + data.h[i] - curve.tau_high(qd[i])));
    }
  }
  EXPECT_LT(worst, 5e-14);         // observed 4e-15
  EXPECT_LT(worst_bounds, 5e-13);  // observed 3e-14
  // the paper's literal form drops h
  tn.include_h = false;
  const VectorXd qd = rnd.vector(m.nv(), 3.0);
  tn.compute(data.M, data.h, qd);
  EXPECT_EQ(tn.lower(), tn.tau_low());
  EXPECT_EQ(tn.upper(), tn.tau_high());
}

TEST(VirtualSpring, ShiftsTheBandByExactlyFOverK) {
  BimanualRows rows(19);
  rows.d_star << 0.01, 0.30, -0.02, 0.0, 0.0, 0.0;
  rows.delta_d << 0.015, 0.015, 0.015, 0.035, 0.035, 0.035;
  const Vector6d low0 = rows.d_low(), high0 = rows.d_high();
  rows.spring_f << 10.0, -5.0, 0.0, 0.5, 0.0, -0.2;
  rows.spring_k << 1000.0, 500.0, 1000.0, 50.0, 50.0, 20.0;
  const Vector6d shift = (Vector6d() << 0.01, -0.01, 0.0, 0.01, 0.0, -0.01).finished();
  EXPECT_LT((rows.d_low() - low0 - shift).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((rows.d_high() - high0 - shift).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((rows.d_star_spring() - rows.d_star - shift).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace duet::ik
