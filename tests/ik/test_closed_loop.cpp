// The IK in closed loop on the robot model alone (no MuJoCo), driven by the Table I sine (shortened:
// 0.05 Hz over 20 s instead of 0.01 Hz over 100 s, which the scenario tests run): position
// amplitude 0.35 m, orientation amplitude 10°, phases 0, π/8, π/4 over the axes, around the home
// pose. Plants: perfect tracking (q = q_ref) and core's own forward dynamics q̈ = M⁻¹(τ − h),
// integrated semi-implicitly, with the inverse-dynamics stabilizer in the loop.
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <numbers>

#include "duet/actuator.hpp"
#include "duet/control/stabilizer.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "duet/pose_generator.hpp"
#include "duet/so3.hpp"
#include "ik_test_util.hpp"

namespace duet::ik {
namespace {

using control::InverseDynamicsStabilizer;
using control::StabilizerGains;
using test::duet_model;
constexpr double kPi = std::numbers::pi;

enum class Plant { PerfectTracking, ForwardDynamics };

struct SineRun {
  double amplitude = 0.35;  // m
  double frequency = 0.05;  // Hz
  double duration = 20.0;   // s
  Plant plant = Plant::PerfectTracking;
  // amplitudes ramped in from 0 by a minimum-jerk s(t) over this time (0: the sine from t = 0, whose
  // phase π/4 puts the target 0.28 m from the home pose at once)
  double ramp_time = 0.0;
};

// Table I sine around X_c with the amplitude scaled by s(t) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t / ramp_time
PoseSample ramped_sine(const Isometry3d& X_c, const SineRun& run, double t) {
  const double w = 2.0 * kPi * run.frequency;
  double s = 1.0, s_dot = 0.0;
  if (run.ramp_time > 0.0 && t < run.ramp_time) {
    const double tau = t / run.ramp_time;
    s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    s_dot = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / run.ramp_time;
  }
  const Vector3d phase(0.0, kPi / 8, kPi / 4);
  Vector3d sn, cs;
  for (int i = 0; i < 3; ++i) {
    sn[i] = std::sin(w * t + phase[i]);
    cs[i] = std::cos(w * t + phase[i]);
  }
  const Vector3d shape = s * sn, shape_dot = s_dot * sn + s * w * cs;
  const double a_o = 10.0 * kPi / 180.0;
  PoseSample out;
  out.X.translation() = X_c.translation() + run.amplitude * shape;
  out.X.linear() = so3::exp(a_o * shape) * X_c.linear();
  out.V.head<3>() = run.amplitude * shape_dot;
  out.V.tail<3>() = so3::left_jacobian(a_o * shape) * (a_o * shape_dot);
  return out;
}

struct Stats {
  double band_excess = -1.0;           // max over samples of the reference d past its band (m or rad)
  double band_excess_late = -1.0;      // the same for t ≥ 5 s (after the start transient)
  double position_excess_late = -1.0;  // position axes only, t ≥ 5 s
  double joint_limit_excess = -1.0;    // max of q_ref past its limits (rad)
  double torque_excess = -1.0;         // max of τ = M q̈ + h past the QP's T-N curve at q̇_ref (N·m)
  double torque_use = 0.0;             // max of τ over the actuator's own T-N limit on its side
  double plant_band_excess = -1.0;     // the measured relative pose past the band
  double tracking_error = 0.0;         // max |q − q_ref|
  double tracking_error_time = 0.0;    // when
  int saturated = 0;                   // cycles in which the stabilizer hit the T-N curve
  int relaxed = 0, held = 0;
  double max_qdd = 0.0;       // max |q̈_ref|
  int conflicts = 0;          // look-ahead conflicts
};

double band_excess(const Vector6d& d, const Vector6d& lo, const Vector6d& hi) {
  return std::max((d - hi).maxCoeff(), (lo - d).maxCoeff());
}

Stats run_sine(const IKSettings& settings, const SineRun& run) {
  const RobotModel& m = duet_model();
  BimanualIK ik(m, settings);
  ik.reset(test::home_q());
  const Isometry3d X_c = ik.X_ref_primary();

  InverseDynamicsStabilizer stabilizer(m, StabilizerGains::uniform(m.nv(), 60.0), settings.tn_knee);
  // this plant has no joint damping or friction: nothing for the stabilizer to feed forward (the
  // MuJoCo plant has them, and the E1 scenario variants check the feed-forward there)
  stabilizer.set_friction_compensation(false);
  RobotData check(m), plant_data(m);
  RelativePoseKinematics measured(m, m.frame_id(settings.frame_primary), m.frame_id(settings.frame_secondary));
  measured.set_R_star(ik.relative_target().linear());
  VectorXd q = ik.q_ref(), qd = ik.qd_ref(), tau(m.nv());
  const VectorXd c = VectorXd::Constant(m.nv(), settings.tn_knee);
  const double planning = 1.0 - settings.tn_headroom;  // the curve the QP plans on
  VectorXd tau_low(m.nv()), tau_high(m.nv()), full_low(m.nv()), full_high(m.nv());

  Stats s;
  const int steps = static_cast<int>(run.duration / settings.dt);
  for (int k = 0; k < steps; ++k) {
    const double t = k * settings.dt;
    const PoseSample target = ramped_sine(X_c, run, t);
    HandTargets desired;
    desired.X_des_primary = target.X;
    desired.V_des_primary = target.V;
    const VectorXd q_ref = ik.q_ref(), qd_ref = ik.qd_ref();
    const CycleReport& r = ik.step(desired);
    s.relaxed += r.outcome == CycleOutcome::Relaxed;
    s.held += r.outcome == CycleOutcome::Held;
    s.max_qdd = std::max(s.max_qdd, ik.qdd_ref().cwiseAbs().maxCoeff());
    s.conflicts += r.lookahead_conflicts;

    // T-N at the reference state the cycle started from: τ = M q̈ + h by RNEA
    rnea(m, check, q_ref, qd_ref, ik.qdd_ref());
    torque_limits(planning * m.tau_max(), planning * m.qd_max(), c, qd_ref, tau_low, tau_high);
    s.torque_excess = std::max({s.torque_excess, (check.tau - tau_high).maxCoeff(), (tau_low - check.tau).maxCoeff()});
    torque_limits(m.tau_max(), m.qd_max(), c, qd_ref, full_low, full_high);
    for (int i = 0; i < m.nv(); ++i) {
      const double limit = check.tau[i] > 0.0 ? full_high[i] : full_low[i];
      if (std::abs(limit) > 1e-6) s.torque_use = std::max(s.torque_use, check.tau[i] / limit);
    }
    // joint limits and band at the new sample
    s.joint_limit_excess =
        std::max({s.joint_limit_excess, (ik.q_ref() - m.q_high()).maxCoeff(), (m.q_low() - ik.q_ref()).maxCoeff()});
    const double e = band_excess(ik.d(), ik.d_low(), ik.d_high());
    s.band_excess = std::max(s.band_excess, e);
    if (t >= 5.0) {
      s.band_excess_late = std::max(s.band_excess_late, e);
      const Vector6d dd = ik.d();
      s.position_excess_late = std::max(
          s.position_excess_late, std::max((dd - ik.d_high()).head<3>().maxCoeff(), (ik.d_low() - dd).head<3>().maxCoeff()));
    }

    if (run.plant == Plant::ForwardDynamics) {
      // stabilizer on the measured state, then the plant: q̈ = M⁻¹(τ − h), semi-implicit Euler
      stabilizer.compute(ik.q_ref(), ik.qd_ref(), ik.qdd_ref(), q, qd, tau);
      crba(m, plant_data, q);
      nonlinear_effects(m, plant_data, q, qd);
      const VectorXd qdd = plant_data.M.llt().solve(tau - plant_data.h);
      qd += settings.dt * qdd;
      q += settings.dt * qd;
      forward_kinematics(m, plant_data, q, qd);
      measured.compute(m, plant_data, qd);
      s.plant_band_excess = std::max(s.plant_band_excess, band_excess(measured.d(), ik.d_low(), ik.d_high()));
      const double err = (q - ik.q_ref()).cwiseAbs().maxCoeff();
      if (err > s.tracking_error) {
        s.tracking_error = err;
        s.tracking_error_time = t;
      }
      s.saturated += stabilizer.saturated();
    }
  }
  return s;
}

IKSettings constrained() {
  IKSettings s;
  s.mode = Mode::Constrained;
  return s;
}
IKSettings task() {
  IKSettings s;
  s.mode = Mode::Task;
  return s;
}

// the hard limits hold in every run
void expect_hard_limits(const Stats& s) {
  EXPECT_LE(s.joint_limit_excess, 0.0);
  EXPECT_LT(s.torque_excess, 1e-9);  // [NUMERIC] the QP's feasibility tolerance on rows of M ~ 1-10
  EXPECT_EQ(s.held, 0);
}

TEST(ClosedLoop, ConstrainedModeNeverLeavesBand) {
  const Stats s = run_sine(constrained(), {});
  EXPECT_LE(s.band_excess, 0.0);  // at every sample, from t = 0
  EXPECT_EQ(s.relaxed, 0);
  expect_hard_limits(s);
}

TEST(ClosedLoop, TaskModeLeavesBandOutsideWorkspace) {
  const Stats s = run_sine(task(), {});
  EXPECT_GT(s.position_excess_late, 0.005);  // observed ≈ 1 cm past ±15 mm near t = 13 s
  expect_hard_limits(s);
}

TEST(ClosedLoop, ConstrainedModeKeepsTighterBand) {
  IKSettings settings = constrained();
  settings.delta_d << 0.005, 0.005, 0.005, kPi / 180, kPi / 180, kPi / 180;  // 5 mm, 1°
  const Stats s = run_sine(settings, {});
  EXPECT_LE(s.band_excess, 0.0);
  expect_hard_limits(s);
}

TEST(ClosedLoop, ConstrainedModeKeepsBandAtLargerAmplitude) {
  SineRun run;
  run.amplitude = 0.45;
  const Stats s = run_sine(constrained(), run);
  EXPECT_LE(s.band_excess, 0.0);
  expect_hard_limits(s);
}

TEST(ClosedLoop, ConstrainedModeKeepsTighterBandAtLargerAmplitude) {
  IKSettings settings = constrained();
  settings.delta_d << 0.005, 0.005, 0.005, kPi / 180, kPi / 180, kPi / 180;
  SineRun run;
  run.amplitude = 0.45;
  const Stats s = run_sine(settings, run);
  EXPECT_LE(s.band_excess, 0.0) << "max |qdd| " << s.max_qdd << " conflicts " << s.conflicts;
  expect_hard_limits(s);
}

TEST(ClosedLoop, ConstrainedModeKeepsBandWithNumericalDrift) {
  IKSettings settings = constrained();
  settings.drift = DriftMethod::Numerical;
  const Stats s = run_sine(settings, {});
  EXPECT_LE(s.band_excess, 0.0);
  expect_hard_limits(s);
}

TEST(ClosedLoop, SmallAngleMapAlsoKeepsBand) {
  // the paper's small-angle rows (19) with the look-ahead: the band still holds at every sample
  IKSettings settings = constrained();
  settings.exact_orientation_map = false;
  const Stats s = run_sine(settings, {});
  EXPECT_LE(s.band_excess, 0.0);
  expect_hard_limits(s);
}

TEST(ClosedLoop, TorqueHeadroomKeepsTheReferenceOnTheShrunkCurve) {
  // the paper's curve is used up to ~its limit by this sine; with a headroom h the QP plans on the
  // curve shrunk to (1 − h): every τ = M q̈ + h of the reference stays within (1 − h) of the limit
  const Stats plain = run_sine(constrained(), {});
  IKSettings settings = constrained();
  settings.tn_headroom = 0.3;
  const Stats s = run_sine(settings, {});
  EXPECT_GT(plain.torque_use, 0.75);
  EXPECT_LE(s.torque_use, 0.7 + 1e-9);
  EXPECT_LE(s.band_excess, 0.0);
  expect_hard_limits(s);
}

TEST(ClosedLoop, DamperAloneLeaksPastAnActiveBound) {
  // without the look-ahead and margin the reference leaves the band by micrometres (q̈ is held over
  // the step but d̈ is not): the reason for duet's discrete-time rows (docs/controller.md)
  IKSettings settings = constrained();
  settings.lookahead = false;
  settings.band_margin.setZero();
  const Stats s = run_sine(settings, {});
  EXPECT_GT(s.band_excess, 1e-7);  // observed 8e-6
  EXPECT_LT(s.band_excess, 1e-4);
}

TEST(ClosedLoop, ConstrainedModeWithForwardDynamicsPlant) {
  SineRun run;
  run.plant = Plant::ForwardDynamics;
  run.ramp_time = 2.0;
  const Stats s = run_sine(constrained(), run);
  EXPECT_LE(s.band_excess, 0.0);
  expect_hard_limits(s);
  EXPECT_LT(s.tracking_error, 1e-2) << "at t = " << s.tracking_error_time << " s; saturated cycles " << s.saturated;      // rad
  EXPECT_LT(s.plant_band_excess, 1e-4);  // observed 9e-6: the band plus the tracking error
}

TEST(ClosedLoop, TaskModeWithForwardDynamicsPlant) {
  SineRun run;
  run.plant = Plant::ForwardDynamics;
  run.ramp_time = 2.0;
  const Stats s = run_sine(task(), run);
  EXPECT_GT(s.position_excess_late, 0.005);
  expect_hard_limits(s);
  EXPECT_LT(s.tracking_error, 1e-2) << "at t = " << s.tracking_error_time << " s; saturated cycles " << s.saturated;
}

}  // namespace
}  // namespace duet::ik
