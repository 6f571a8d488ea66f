// The spring force ramp (spring_ramp.hpp, docs/controller.md "Spring ramp"): f of (23) follows
// the min-jerk blend from its value at the change to the new one, checked against the blend
// written out independently; value and rate continuous; a retarget mid-ramp continues from f, ḟ and
// f̈, checked against the quintic of its boundary conditions; T = 0 is the paper's step, bit for bit.
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/LU>
#include <limits>

#include "duet/error.hpp"
#include "duet/ik/spring_ramp.hpp"

namespace duet::ik {
namespace {

// the min-jerk position profile, its own way: ∫₀ˢ 30u²(1 − u)² du = 6s⁵ − 15s⁴ + 10s³
double blend(double s) { return 6.0 * std::pow(s, 5) - 15.0 * std::pow(s, 4) + 10.0 * std::pow(s, 3); }
double blend_rate(double s) { return 30.0 * s * s * (1.0 - s) * (1.0 - s); }

const Vector6d kFrom = (Vector6d() << 1.0, -2.0, 0.5, 0.0, 0.1, -0.3).finished();
const Vector6d kTo = (Vector6d() << -9.0, 4.0, 0.5, 2.0, -0.1, 0.0).finished();

TEST(SpringRamp, FollowsTheMinJerkBlendFromStartToEnd) {
  const double T = 0.8, dt = 1e-3;
  SpringRamp ramp;
  ramp.set_duration(T);
  ramp.reset(kFrom);
  ramp.retarget(kTo);
  // start: f_0 with zero rate; then each cycle τ = k dt against the independent blend
  EXPECT_TRUE(ramp.ramping());
  EXPECT_LT((ramp.value() - kFrom).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(ramp.rate().cwiseAbs().maxCoeff(), 0.0);
  const int steps = static_cast<int>(std::lround(T / dt));
  double worst = 0.0, worst_rate = 0.0;
  for (int k = 1; k <= steps; ++k) {
    ramp.advance(dt);
    const double s = std::min(k * dt / T, 1.0);
    worst = std::max(worst, (ramp.value() - (kFrom + (kTo - kFrom) * blend(s))).cwiseAbs().maxCoeff());
    worst_rate = std::max(worst_rate, (ramp.rate() - (kTo - kFrom) * (blend_rate(s) / T)).cwiseAbs().maxCoeff());
    if (k == steps / 2) {  // middle: σ(½) = ½
      EXPECT_LT((ramp.value() - 0.5 * (kFrom + kTo)).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_rate, 1e-10);
  // end: exactly f_1, the rate zero, and it stays there
  ramp.advance(dt);  // the clock may stop one rounding short of T
  EXPECT_FALSE(ramp.ramping());
  EXPECT_EQ(ramp.value(), kTo);
  EXPECT_EQ(ramp.rate().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(ramp.accel().cwiseAbs().maxCoeff(), 0.0);
}

TEST(SpringRamp, ValueAndRateAreContinuous) {
  // f sampled each cycle before, through and after the ramp: increments bounded by the peak rate
  // (1.875 |Δf| / T) times dt; the rate starts and ends at 0 and matches the difference quotient
  // of f to O(dt²); the acceleration the difference quotient of the rate
  const double T = 0.5, dt = 1e-3;
  const double peak_rate = 1.875 * (kTo - kFrom).cwiseAbs().maxCoeff() / T;
  SpringRamp ramp;
  ramp.set_duration(T);
  ramp.reset(kFrom);
  for (int k = 0; k < 10; ++k) ramp.advance(dt);  // at rest: nothing moves
  EXPECT_EQ(ramp.value(), kFrom);
  ramp.retarget(kTo);
  Vector6d prev = ramp.value(), prev_rate = ramp.rate();
  double worst_step = 0.0, worst_rate_fd = 0.0, worst_accel_fd = 0.0, worst_rate_step = 0.0;
  for (int k = 0; k < 700; ++k) {
    const Vector6d before = ramp.value(), rate_before = ramp.rate(), accel_before = ramp.accel();
    ramp.advance(dt);
    worst_step = std::max(worst_step, (ramp.value() - prev).cwiseAbs().maxCoeff());
    worst_rate_step = std::max(worst_rate_step, (ramp.rate() - prev_rate).cwiseAbs().maxCoeff());
    if (ramp.ramping()) {
      // trapezoid: (f(τ+dt) − f(τ))/dt = ½(ḟ(τ) + ḟ(τ+dt)) + O(dt² f⃛)
      const Vector6d fd = (ramp.value() - before) / dt, mean_rate = 0.5 * (rate_before + ramp.rate());
      worst_rate_fd = std::max(worst_rate_fd, (fd - mean_rate).cwiseAbs().maxCoeff());
      const Vector6d fd2 = (ramp.rate() - rate_before) / dt, mean_accel = 0.5 * (accel_before + ramp.accel());
      worst_accel_fd = std::max(worst_accel_fd, (fd2 - mean_accel).cwiseAbs().maxCoeff());
    }
    prev = ramp.value();
    prev_rate = ramp.rate();
  }
  EXPECT_LE(worst_step, peak_rate * dt * (1.0 + 1e-9));
  // the rate's increments: |f̈| ≤ 5.78 |Δf| / T²
  EXPECT_LE(worst_rate_step, 5.78 * (kTo - kFrom).cwiseAbs().maxCoeff() / (T * T) * dt);
  // O(dt²) with f⃛ ≤ 60 |Δf| / T³ = 4800 N/s³ here: 4800·1e-6/12 ≈ 4e-4; ten times above
  EXPECT_LT(worst_rate_fd, 5e-3);
  EXPECT_LT(worst_accel_fd, 0.5);  // f⁗ ≤ 360 |Δf| / T⁴ ≈ 6e4: 6e4·1e-6/12 ≈ 5e-3, x100 for the ends
  EXPECT_EQ(ramp.value(), kTo);
  EXPECT_EQ(ramp.rate().cwiseAbs().maxCoeff(), 0.0);
}

TEST(SpringRamp, ZeroDurationIsTheStep) {
  SpringRamp ramp;  // default T = 0
  EXPECT_EQ(ramp.duration(), 0.0);
  ramp.reset(kFrom);
  ramp.retarget(kTo);
  EXPECT_FALSE(ramp.ramping());
  EXPECT_EQ(ramp.value(), kTo);  // bit for bit
  EXPECT_EQ(ramp.rate().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(ramp.accel().cwiseAbs().maxCoeff(), 0.0);
  ramp.advance(1e-3);
  EXPECT_EQ(ramp.value(), kTo);
}

// The quintic in s = τ/T with p(0) = f_0, p'(0) = v_0, p''(0) = a_0, p(1) = f_1, p'(1) = p''(1) = 0,
// its own way: the coefficients from the 6×6 system of the boundary conditions
struct Quintic {
  Eigen::Matrix<double, 6, 6> c;  // c(i, axis): the coefficient of sⁱ
  Quintic(const Vector6d& f0, const Vector6d& v0, const Vector6d& a0, const Vector6d& f1) {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    A(0, 0) = 1.0;  // p(0)
    A(1, 1) = 1.0;  // p'(0)
    A(2, 2) = 2.0;  // p''(0)
    for (int i = 0; i < 6; ++i) {
      A(3, i) = 1.0;  // p(1)
      A(4, i) = i;  // p'(1)
      A(5, i) = i * (i - 1.0);  // p''(1)
    }
    Eigen::Matrix<double, 6, 6> B;
    B << f0.transpose(), v0.transpose(), a0.transpose(), f1.transpose(), Vector6d::Zero().transpose(),
        Vector6d::Zero().transpose();
    c = A.partialPivLu().solve(B);
  }
  Vector6d value(double s) const {
    Vector6d p = Vector6d::Zero();
    for (int i = 0; i < 6; ++i) p += c.row(i).transpose() * std::pow(s, i);
    return p;
  }
};

TEST(SpringRamp, RetargetDuringARampKeepsValueRateAndAccelerationContinuous) {
  const double T = 0.4, dt = 1e-3;
  SpringRamp ramp;
  ramp.set_duration(T);
  ramp.reset(kFrom);
  ramp.retarget(kTo);
  for (int k = 0; k < 100; ++k) ramp.advance(dt);
  const Vector6d now = ramp.value(), rate = ramp.rate(), accel = ramp.accel();
  ASSERT_GT(rate.cwiseAbs().maxCoeff(), 1.0);  // mid-ramp: moving
  ramp.retarget(kTo);  // the same target: nothing restarts
  EXPECT_EQ(ramp.value(), now);
  EXPECT_EQ(ramp.rate(), rate);
  ramp.retarget(kFrom);  // back: from where f is, as fast as it moves, over a whole T
  EXPECT_LT((ramp.value() - now).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ramp.rate() - rate).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ramp.accel() - accel).cwiseAbs().maxCoeff(), 1e-9);
  const Quintic q(now, rate * T, accel * T * T, kFrom);
  double worst = 0.0;
  for (int k = 1; k <= 400; ++k) {
    ramp.advance(dt);
    worst = std::max(worst, (ramp.value() - q.value(std::min(k * dt / T, 1.0))).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-11);
  ramp.advance(dt);
  EXPECT_FALSE(ramp.ramping());
  EXPECT_EQ(ramp.value(), kFrom);
  EXPECT_EQ(ramp.rate().cwiseAbs().maxCoeff(), 0.0);
}

TEST(SpringRamp, DurationIsChecked) {
  SpringRamp ramp;
  EXPECT_THROW(ramp.set_duration(-0.1), InputError);
  EXPECT_THROW(ramp.set_duration(std::numeric_limits<double>::infinity()), InputError);
  EXPECT_THROW(ramp.set_duration(std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_NO_THROW(ramp.set_duration(0.0));
}

TEST(SpringRamp, BlendEndsAndMiddle) {
  EXPECT_EQ(min_jerk_blend(0.0), 0.0);
  EXPECT_EQ(min_jerk_blend(1.0), 1.0);
  EXPECT_EQ(min_jerk_blend(0.5), 0.5);
  EXPECT_EQ(min_jerk_blend(-1.0), 0.0);  // clamped
  EXPECT_EQ(min_jerk_blend(2.0), 1.0);
  EXPECT_EQ(min_jerk_blend_rate(0.0), 0.0);
  EXPECT_EQ(min_jerk_blend_rate(1.0), 0.0);
  EXPECT_EQ(min_jerk_blend_rate(0.5), 1.875);
  EXPECT_EQ(min_jerk_blend_accel(0.0), 0.0);
  EXPECT_EQ(min_jerk_blend_accel(1.0), 0.0);
  for (double s = 0.05; s < 1.0; s += 0.1) {
    EXPECT_NEAR(min_jerk_blend(s), blend(s), 1e-14);
    EXPECT_NEAR(min_jerk_blend_rate(s), blend_rate(s), 1e-13);
    EXPECT_NEAR(min_jerk_blend_accel(s), 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s), 1e-12);
  }
}

}  // namespace
}  // namespace duet::ik
