// The control cycle's contract: no heap allocation once warmed up, run-time switches without a jump,
// infeasible QPs relaxed, bad input held (never NaN), the discrete-time rows neutral far from bounds.
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numbers>

#include "duet/actuator.hpp"
#include "duet/control/stabilizer.hpp"
#include "duet/error.hpp"
#include "duet/ik/balance.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "duet/ik/self_collision.hpp"
#include "duet/so3.hpp"
#include "ik_test_util.hpp"

// Counting allocator (tests/support/malloc_counter.hpp): the library is compiled without
// EIGEN_RUNTIME_NO_MALLOC, so Eigen's check sees only this file's code; every heap allocation of
// the process is counted while g_counting is set (not under the sanitizers).
#include "malloc_counter.hpp"
using duet::test::g_allocations;
using duet::test::g_counting;

namespace duet::ik {
namespace {

using control::InverseDynamicsStabilizer;
using control::StabilizerGains;
using test::duet_model;
constexpr double kPi = std::numbers::pi;

// a slow circle of the primary hand around its home pose
HandTargets circle(const Isometry3d& X_home, double t, double radius) {
  const double w = 2.0 * kPi * 0.2;
  HandTargets h;
  h.X_des_primary = X_home;
  h.X_des_primary.translation() += radius * Vector3d(0.0, std::cos(w * t) - 1.0, std::sin(w * t));
  h.V_des_primary.setZero();
  h.V_des_primary.head<3>() = radius * w * Vector3d(0.0, -std::sin(w * t), std::cos(w * t));
  return h;
}

TEST(Cycle, CycleDoesNotAllocate) {
  const RobotModel& m = duet_model();
  // the analytic and the numerical drift, the analytic one with the self-collision rows (a wide
  // influence distance: every cycle fills them), and with the balance rows
  for (int variant = 0; variant < 4; ++variant) {
    IKSettings settings;
    settings.drift = variant == 1 ? DriftMethod::Numerical : DriftMethod::Analytic;
    ConstraintBlocks blocks;
    if (variant == 2) {
      settings.self_collision.enabled = true;
      settings.self_collision.influence_distance = 0.3;
      blocks.push_back(std::make_unique<SelfCollisionBlock>(m, test::duet_collision_model(), 8));
    }
    if (variant == 3) {
      settings.balance.enabled = true;
      blocks.push_back(std::make_unique<BalanceBlock>(m));
    }
    BimanualIK ik(m, settings, std::move(blocks));
    ik.reset(test::home_q());
    InverseDynamicsStabilizer stabilizer(m, StabilizerGains::uniform(m.nv(), 60.0));
    VectorXd tau(m.nv()), q = test::home_q(), qd = VectorXd::Zero(m.nv());
    const Isometry3d X_home = ik.X_ref_primary();
    // warm up, through both modes and the relaxed path (a spring pulling far out of reach)
    for (int k = 0; k < 200; ++k) ik.step(circle(X_home, k * 1e-3, 0.3));
    ik.set_mode(Mode::Task);
    for (int k = 0; k < 50; ++k) ik.step(circle(X_home, k * 1e-3, 0.3));
    ik.set_mode(Mode::Constrained);
    Vector6d f = Vector6d::Zero();
    f[0] = 1e4;  // f/k = 10 m
    ik.set_spring(f, Vector6d::Constant(1e3));
    ik.step(circle(X_home, 0.0, 0.3));
    ik.set_spring(Vector6d::Zero(), Vector6d::Constant(1e3));

    int relaxed = 0;
    g_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
    for (int k = 0; k < 500; ++k) {
      const CycleReport& r = ik.step(circle(X_home, 0.25 + k * 1e-3, 0.3));
      relaxed += r.outcome == CycleOutcome::Relaxed;
      stabilizer.compute(ik.q_ref(), ik.qd_ref(), ik.qdd_ref(), q, qd, tau);
    }
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;
    if (DUET_COUNT_MALLOC) {
      EXPECT_EQ(g_allocations.load(), 0) << "variant " << variant;
    }
    if (variant == 2) {
      EXPECT_EQ(ik.report().self_collision_rows, 8);
    }
  }
}

// Every method's cycle (Mode; nullspace with and without its clamping loop) allocates nothing once
// warmed up, through a reach out of the workspace that binds the joint limits and relaxes the rows.
TEST(Cycle, EveryMethodsCycleDoesNotAllocate) {
  const RobotModel& m = duet_model();
  struct Variant {
    Mode mode;
    bool clamping_loop;
  };
  for (const Variant v : {Variant{Mode::Task, true}, Variant{Mode::Constrained, true}, Variant{Mode::Nullspace, true},
                          Variant{Mode::Nullspace, false}, Variant{Mode::VelocityBox, true},
                          Variant{Mode::Hierarchical, true}}) {
    IKSettings settings;
    settings.mode = v.mode;
    settings.clamping_loop = v.clamping_loop;
    settings.W_relative = Vector6d::Constant(v.mode == Mode::Task ? 1.0 : 0.0);
    BimanualIK ik(m, settings);
    ik.reset(test::home_q());
    const Isometry3d X_home = ik.X_ref_primary();
    for (int k = 0; k < 300; ++k) ik.step(circle(X_home, k * 1e-3, 0.6));
    int active = 0;
    g_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
    for (int k = 0; k < 500; ++k) {
      const CycleReport& r = ik.step(circle(X_home, 0.3 + k * 1e-3, 0.6));
      active += r.active_bounds > 0;
    }
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;
    EXPECT_GT(active, 0) << to_string(v.mode) << ": the limits never acted, the test proves less";
    if (DUET_COUNT_MALLOC) {
      EXPECT_EQ(g_allocations.load(), 0) << to_string(v.mode);
    }
  }
}

// saturated(i) names exactly the joints whose torque was clamped to their T-N limits at the measured
// q̇ (the summary's stabilizer.saturated_cycles_by_joint counts them)
TEST(Stabilizer, SaturatedJointsAreThoseClampedToTheirCurve) {
  const RobotModel& m = duet_model();
  InverseDynamicsStabilizer stabilizer(m, StabilizerGains::uniform(m.nv(), 100.0));
  const VectorXd q = test::home_q(), zero = VectorXd::Zero(m.nv());
  VectorXd qd = zero, q_ref = q, tau(m.nv()), low(m.nv()), high(m.nv());
  stabilizer.compute(q_ref, zero, zero, q, qd, tau);  // holding the home pose: gravity only
  EXPECT_FALSE(stabilizer.saturated());
  for (int i = 0; i < m.nv(); ++i) EXPECT_FALSE(stabilizer.saturated(i)) << i;
  // 1 rad of error on the torso yaw and the right elbow (ω = 100: 1e4 rad/s² asked), moving at
  // 1 rad/s on the left wrist
  q_ref[0] += 1.0;
  q_ref[7] -= 1.0;
  qd[17] = 1.0;
  stabilizer.compute(q_ref, zero, zero, q, qd, tau);
  torque_limits(m.tau_max(), m.qd_max(), VectorXd::Constant(m.nv(), 0.5), qd, low, high);
  int clamped = 0;
  for (int i = 0; i < m.nv(); ++i) {
    const bool at_limit = tau[i] == low[i] || tau[i] == high[i];
    EXPECT_EQ(stabilizer.saturated(i), at_limit) << i;
    clamped += at_limit;
  }
  EXPECT_TRUE(stabilizer.saturated(0));
  EXPECT_TRUE(stabilizer.saturated(7));
  EXPECT_TRUE(stabilizer.saturated());
  EXPECT_LT(clamped, m.nv());  // not every joint
}

// the feed-forward of the URDF's passive torques: with it on, τ grows by exactly D q̇_ref +
// F tanh(q̇_ref / v_f) (unsaturated); the model carries the URDF's values (the sim test
// CoreModelHasMujocosJointDampingAndFriction checks them against MuJoCo's)
TEST(Stabilizer, FeedsTheUrdfDampingAndFrictionForward) {
  const RobotModel& m = duet_model();
  ASSERT_GT(m.damping().minCoeff(), 0.0);
  ASSERT_GT(m.friction().maxCoeff(), 0.0);
  InverseDynamicsStabilizer stabilizer(m, StabilizerGains::uniform(m.nv(), 100.0));
  EXPECT_TRUE(stabilizer.friction_compensation());  // on by default
  test::Random rnd(31);
  const VectorXd q = test::home_q(), zero = VectorXd::Zero(m.nv());
  VectorXd qd_ref = rnd.vector(m.nv(), 0.05), tau_on(m.nv()), tau_off(m.nv());
  const VectorXd q_ref = q + rnd.vector(m.nv(), 1e-3);
  stabilizer.compute(q_ref, qd_ref, zero, q, qd_ref, tau_on);
  ASSERT_FALSE(stabilizer.saturated());
  stabilizer.set_friction_compensation(false);
  stabilizer.compute(q_ref, qd_ref, zero, q, qd_ref, tau_off);
  // the dry friction on the loop's commanded speed q̇_c = q̇_ref + (K_p / K_d)(q_ref − q) = q̇_ref + (ω / 2) e
  for (int i = 0; i < m.nv(); ++i) {
    const double qd_c = qd_ref[i] + 50.0 * (q_ref[i] - q[i]);
    const double expected = m.damping()[i] * qd_ref[i] +
                            m.friction()[i] * std::tanh(qd_c / InverseDynamicsStabilizer::kFrictionVelocity);
    EXPECT_NEAR(tau_on[i] - tau_off[i], expected, 1e-12) << i;
    EXPECT_NEAR(stabilizer.commanded_speed()[i], qd_c, 1e-15) << i;
  }
  // a joint at rest behind its resting reference: its dry friction is fed forward towards the
  // reference (on q̇_ref alone it would get none and stick, F / (M K_p) short of it), and none once
  // on it
  VectorXd q_behind = q, tau_at(m.nv());
  q_behind[3] -= 2e-3;
  stabilizer.set_friction_compensation(true);
  stabilizer.compute(q, zero, zero, q_behind, zero, tau_on);
  stabilizer.set_friction_compensation(false);
  stabilizer.compute(q, zero, zero, q_behind, zero, tau_off);
  EXPECT_NEAR(tau_on[3] - tau_off[3], m.friction()[3] * std::tanh(0.1 / InverseDynamicsStabilizer::kFrictionVelocity),
              1e-12);
  EXPECT_GT(tau_on[3] - tau_off[3], 0.99 * m.friction()[3]);
  stabilizer.set_friction_compensation(true);
  stabilizer.compute(q, zero, zero, q, zero, tau_on);
  stabilizer.set_friction_compensation(false);
  stabilizer.compute(q, zero, zero, q, zero, tau_at);
  EXPECT_NEAR(tau_on[3], tau_at[3], 1e-12);
}

TEST(Cycle, RunTimeSwitchesKeepReferenceContinuous) {
  // mode, bimanual state, tolerance and spring switched between cycles: q_ref and q̇_ref continue
  // from where they were (the cycle only integrates), the band holds at every sample in constrained
  // mode, and q̈ stays within what the T-N rows allow (no solver failure)
  const RobotModel& m = duet_model();
  IKSettings settings;
  BimanualIK ik(m, settings);
  ik.reset(test::home_q());
  const Isometry3d X_home = ik.X_ref_primary();
  const Isometry3d X_home_B = ik.X_ref_secondary();
  double worst_jump = 0.0, worst_excess = -1.0;
  int not_solved = 0;
  double t = 0.0;
  auto run = [&](int steps, bool check_band) {
    for (int k = 0; k < steps; ++k, t += settings.dt) {
      HandTargets h = circle(X_home, t, 0.05);
      h.X_des_secondary = X_home_B;
      const VectorXd q0 = ik.q_ref(), qd0 = ik.qd_ref();
      const CycleReport& r = ik.step(h);
      not_solved += r.outcome != CycleOutcome::Solved;
      // the integrator's own step: no other change of the reference
      const VectorXd q_expected = q0 + settings.dt * qd0 + 0.5 * settings.dt * settings.dt * ik.qdd_ref();
      worst_jump = std::max(worst_jump, (ik.q_ref() - q_expected).cwiseAbs().maxCoeff());
      if (check_band)
        worst_excess = std::max({worst_excess, (ik.d() - ik.d_high()).maxCoeff(), (ik.d_low() - ik.d()).maxCoeff()});
    }
  };
  run(1000, true);
  ik.set_mode(Mode::Task);
  run(1000, false);
  ik.set_bimanual(false);  // each hand its own target
  run(1000, false);
  ik.set_bimanual(true);
  ik.set_mode(Mode::Constrained);
  run(1000, false);  // the band may be re-entered here (the damper pulls back)
  Vector6d tol;
  tol << 0.01, 0.01, 0.01, kPi / 180, kPi / 180, kPi / 180;
  ik.set_tolerance(tol);
  run(1000, false);
  run(1000, true);
  Vector6d f = Vector6d::Zero(), k = Vector6d::Constant(1e3);
  f[1] = 3.0;  // 3 mm along y of the primary hand
  ik.set_spring(f, k);
  run(2000, true);
  EXPECT_EQ(not_solved, 0);
  EXPECT_LT(worst_jump, 1e-15);
  EXPECT_LE(worst_excess, 0.0);
  // the spring moved the band and the reference followed it
  EXPECT_NEAR(ik.d_low()[1] + tol[1], ik.relative_target().translation()[1] + 3e-3, 1e-15);
}

TEST(Cycle, SpringRampKeepsReferenceInMovingBand) {
  // the spring engaged (bimanual switched on) with f/k = 20 mm against a ±1 mm band: as a step
  // (spring_ramp = 0, the paper) the reference starts 19 mm outside the band; over a 0.5 s ramp the
  // f of (23) follows the min-jerk blend, the band moves continuously, the reference never leaves
  // it, every QP is solved and the ramping cycles allocate nothing
  const RobotModel& m = duet_model();
  Vector6d f = Vector6d::Zero(), k = Vector6d::Constant(1e3);
  f[1] = 20.0;  // 20 mm along y of the primary hand
  for (const double ramp : {0.0, 0.5}) {
    IKSettings settings;
    settings.delta_d << 1e-3, 1e-3, 1e-3, kPi / 360, kPi / 360, kPi / 360;
    settings.spring_ramp = ramp;
    settings.mode = Mode::Task;
    settings.bimanual = false;
    settings.spring_f = f;
    settings.spring_k = k;
    BimanualIK ik(m, settings);
    ik.reset(test::home_q());
    HandTargets h;
    h.X_des_primary = ik.X_ref_primary();
    h.X_des_secondary = ik.X_ref_secondary();
    for (int i = 0; i < 50; ++i) ik.step(h);  // disengaged: f is not used
    const Vector6d d_low_0 = ik.d_low() - f.cwiseQuotient(k);  // the band about d* alone
    ik.set_bimanual(true);
    ik.set_mode(Mode::Constrained);
    if (ramp == 0.0) {
      EXPECT_EQ(ik.spring_force(), f);  // the step, at once
      ik.step(h);
      EXPECT_GT((ik.d_low() - ik.d()).maxCoeff(), 0.018);
      continue;
    }
    EXPECT_EQ(ik.spring_force(), Vector6d::Zero());  // engaging starts from no force
    const int steps = static_cast<int>(std::lround(ramp / settings.dt));
    double worst_excess = -1.0, worst_profile = 0.0, worst_band_step = 0.0;
    int not_solved = 0;
    Vector6d d_low_prev = ik.d_low();
    g_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
    for (int i = 0; i < steps + 200; ++i) {
      // f at τ = i dt against the blend written out: 6s⁵ − 15s⁴ + 10s³
      const double s = std::min(i * settings.dt / ramp, 1.0);
      const double sigma = s * s * s * (6.0 * s * s - 15.0 * s + 10.0);
      worst_profile = std::max(worst_profile, (ik.spring_force() - sigma * f).cwiseAbs().maxCoeff());
      const CycleReport& r = ik.step(h);
      not_solved += r.outcome != CycleOutcome::Solved;
      worst_excess = std::max({worst_excess, (ik.d() - ik.d_high()).maxCoeff(), (ik.d_low() - ik.d()).maxCoeff()});
      worst_band_step = std::max(worst_band_step, (ik.d_low() - d_low_prev).cwiseAbs().maxCoeff());
      d_low_prev = ik.d_low();
    }
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;
    if (DUET_COUNT_MALLOC) {
      EXPECT_EQ(g_allocations.load(), 0);
    }
    EXPECT_LT(worst_profile, 1e-12);
    EXPECT_EQ(ik.spring_force(), f);  // the end: exactly the commanded f
    EXPECT_EQ(not_solved, 0);
    EXPECT_LE(worst_excess, 0.0);
    // the band moved by f/k, at most 1.875 (f/k)/T·dt per cycle
    EXPECT_LE(worst_band_step, 1.875 * 0.02 / ramp * settings.dt * (1.0 + 1e-6));
    EXPECT_NEAR(ik.d_low()[1], d_low_0[1] + 0.02, 1e-12);
  }
}

TEST(Cycle, InfeasibleQPIsRelaxedAndRecovers) {
  // a spring asking for the hands 10 m further apart: the damper wants d̈ ≈ ω_n² · 10 m, beyond the
  // T-N limits, so the QP is infeasible; the slack QP gives the least violation and the cycle goes on
  const RobotModel& m = duet_model();
  BimanualIK ik(m, IKSettings{});
  ik.reset(test::home_q());
  const Isometry3d X_home = ik.X_ref_primary();
  Vector6d f = Vector6d::Zero();
  f[0] = 1e4;
  ik.set_spring(f, Vector6d::Constant(1e3));
  const CycleReport& r = ik.step(circle(X_home, 0.0, 0.0));
  EXPECT_EQ(r.status, qp::Status::Infeasible);
  EXPECT_EQ(r.outcome, CycleOutcome::Relaxed);
  EXPECT_EQ(r.relaxed_status, qp::Status::Optimal);
  EXPECT_GT(r.max_slack, 1.0);
  EXPECT_TRUE(ik.qdd_ref().allFinite());
  // per axis: the most on x, the axis the spring pulls (T-N couples the others), and each is what
  // its row of the relaxed QP was moved by: l ≤ (C q̈)_i + s_i ≤ u, at l where s_i > 0 (the row's
  // lower side moved), at u where s_i < 0
  EXPECT_DOUBLE_EQ(r.band_slack.cwiseAbs().maxCoeff(), r.max_slack);
  EXPECT_DOUBLE_EQ(r.band_slack[0], r.max_slack);
  // moving the band suffices, so the T-N rows (relaxed last) keep their bounds
  EXPECT_EQ(r.torque_slack_joint, -1);
  EXPECT_EQ(r.torque_slack, 0.0);
  const qp::Problem& p = ik.problem();
  for (int i = 0; i < 6; ++i) {
    const double row = p.C.row(i).dot(ik.qdd_ref()), s = r.band_slack[i];
    const double tol = 1e-6 * std::max({1.0, std::abs(p.l[i]), std::abs(p.u[i])});
    EXPECT_GE(row + s, p.l[i] - tol) << i;
    EXPECT_LE(row + s, p.u[i] + tol) << i;
    if (s > tol) EXPECT_NEAR(row + s, p.l[i], tol) << i;
    if (s < -tol) EXPECT_NEAR(row + s, p.u[i], tol) << i;
  }
  ik.set_spring(Vector6d::Zero(), Vector6d::Constant(1e3));
  int solved = 0;
  for (int k = 0; k < 500; ++k) solved += ik.step(circle(X_home, 0.0, 0.0)).outcome == CycleOutcome::Solved;
  EXPECT_EQ(solved, 500);
  EXPECT_TRUE(ik.report().band_slack.isZero());  // a solved cycle has none
}

TEST(Cycle, TorqueRowsThatTheJointBoundsExcludeAreRelaxedNotHeld) {
  // task mode (no band): q̈ boxed to ±0.01 rad/s² by the joint-limit bounds and T-N planned on 1 % of
  // the curve; at home gravity alone needs more than that on the shoulders, so M q̈ + h cannot reach
  // the T-N box: the hard rows exclude each other. The least-violation QP keeps the bounds (hard) and
  // moves the T-N rows; the report gives the largest move and its joint
  const RobotModel& m = duet_model();
  IKSettings settings;
  settings.mode = Mode::Task;
  settings.qdd_max = 0.01;
  settings.tn_headroom = 0.99;
  BimanualIK ik(m, settings);
  ik.reset(test::home_q());
  const CycleReport& r = ik.step(circle(ik.X_ref_primary(), 0.0, 0.0));
  EXPECT_EQ(r.status, qp::Status::Infeasible);
  ASSERT_EQ(r.outcome, CycleOutcome::Relaxed);
  EXPECT_TRUE(r.band_slack.isZero());
  ASSERT_GE(r.torque_slack_joint, 0);
  EXPECT_GT(r.torque_slack, 0.0);
  const qp::Problem& p = ik.problem();
  const VectorXd& qdd = ik.qdd_ref();
  EXPECT_TRUE((qdd.array() >= p.lb.array() - 1e-9).all() && (qdd.array() <= p.ub.array() + 1e-9).all());
  // the T-N rows (after the band's six): none outside its box by more than torque_slack, and the
  // reported joint's row outside by exactly that (to the solver's tolerance)
  const BlockPlace& tn = ik.layout().places()[1];
  ASSERT_EQ(ik.blocks()[1]->name(), "torque_speed");
  double worst = 0.0;
  int worst_joint = -1;
  for (int i = 0; i < tn.size; ++i) {
    const int row = tn.offset + i;
    const double Cq = p.C.row(row).dot(qdd);
    const double out = std::max({p.l[row] - Cq, Cq - p.u[row], 0.0});
    if (out > worst) worst = out, worst_joint = i;
  }
  EXPECT_EQ(worst_joint, r.torque_slack_joint);
  EXPECT_NEAR(worst, r.torque_slack, 1e-6 * std::max(1.0, r.torque_slack));
  EXPECT_DOUBLE_EQ(r.max_slack, r.torque_slack);

  // the next such cycle, through both least-violation QPs, allocates nothing
  g_allocations = 0;
  g_counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  const CycleOutcome next = ik.step(circle(ik.X_ref_primary(), 0.0, 0.0)).outcome;
  Eigen::internal::set_is_malloc_allowed(true);
  g_counting = false;
  EXPECT_EQ(next, CycleOutcome::Relaxed);
  EXPECT_GE(ik.report().torque_slack_joint, 0);
  if (DUET_COUNT_MALLOC) {
    EXPECT_EQ(g_allocations.load(), 0);
  }
}

TEST(Cycle, NaNTargetIsHeldNeverEmitted) {
  const RobotModel& m = duet_model();
  BimanualIK ik(m, IKSettings{});
  ik.reset(test::home_q());
  const Isometry3d X_home = ik.X_ref_primary();
  for (int k = 0; k < 100; ++k) ik.step(circle(X_home, k * 1e-3, 0.1));
  const VectorXd qd_before = ik.qd_ref();
  HandTargets bad = circle(X_home, 0.1, 0.1);
  bad.X_des_primary.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const CycleReport& r = ik.step(bad);
  EXPECT_EQ(r.outcome, CycleOutcome::Held);
  EXPECT_TRUE(ik.q_ref().allFinite());
  EXPECT_TRUE(ik.qd_ref().allFinite());
  // hold: q̈ = −hold_damping q̇_ref
  EXPECT_LT((ik.qdd_ref() + IKSettings{}.hold_damping * qd_before).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(ik.step(circle(X_home, 0.101, 0.1)).outcome, CycleOutcome::Solved);
}

TEST(Cycle, HoldDeceleratesWithoutASolveAndSolvingResumes) {
  // the reaction to a blind sensor (docs/faults.md): q̈ = −c q̇_ref, integrated like any cycle
  const RobotModel& m = duet_model();
  BimanualIK ik(m, IKSettings{});
  ik.reset(test::home_q());
  const Isometry3d X_home = ik.X_ref_primary();
  for (int k = 0; k < 100; ++k) ik.step(circle(X_home, k * 1e-3, 0.1));
  const double c = IKSettings{}.hold_damping, dt = IKSettings{}.dt;
  const VectorXd q0 = ik.q_ref(), qd0 = ik.qd_ref();
  ASSERT_GT(qd0.norm(), 1e-3);
  g_allocations = 0;
  g_counting = true;
  const CycleReport& r = ik.hold();
  g_counting = false;
  if (DUET_COUNT_MALLOC) {
    EXPECT_EQ(g_allocations.load(), 0);
  }
  EXPECT_EQ(r.outcome, CycleOutcome::Held);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LT((ik.qdd_ref() + c * qd0).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ik.q_ref() - (q0 + dt * qd0 - 0.5 * dt * dt * c * qd0)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ik.qd_ref() - (1.0 - c * dt) * qd0).cwiseAbs().maxCoeff(), 1e-15);
  for (int k = 0; k < 9; ++k) ik.hold();  // ten cycles: the speed falls by (1 − c Δt)^10
  EXPECT_NEAR(ik.qd_ref().norm(), std::pow(1.0 - c * dt, 10) * qd0.norm(), 1e-12);
  EXPECT_EQ(ik.step(circle(X_home, 0.110, 0.1)).outcome, CycleOutcome::Solved);
}

TEST(Cycle, LookaheadChangesNothingFarFromBounds) {
  // a 5 cm circle keeps d millimetres inside the band; with and without the discrete-time rows
  // (look-ahead and margin) the references agree to the last bit
  const RobotModel& m = duet_model();
  IKSettings with, without;
  without.lookahead = false;
  without.band_margin.setZero();
  BimanualIK a(m, with), b(m, without);
  a.reset(test::home_q());
  b.reset(test::home_q());
  const Isometry3d X_home = a.X_ref_primary();
  double worst = 0.0, closest = 1.0;
  for (int k = 0; k < 5000; ++k) {
    const HandTargets h = circle(X_home, k * 1e-3, 0.05);
    a.step(h);
    b.step(h);
    worst = std::max(worst, (a.qdd_ref() - b.qdd_ref()).cwiseAbs().maxCoeff());
    closest = std::min(closest, a.margin().minCoeff());
  }
  EXPECT_GT(closest, 1e-4);  // far from the bounds throughout
  EXPECT_EQ(worst, 0.0);
}

TEST(Cycle, SettingsAreCheckedAtSetUp) {
  const RobotModel& m = duet_model();
  BimanualIK ik(m, IKSettings{});
  IKSettings bad;
  bad.spring_k[2] = 0.0;
  EXPECT_THROW(ik.set_settings(bad), InputError);
  bad = IKSettings{};
  bad.W2 = bad.W3 = 0.0;
  EXPECT_THROW(ik.set_settings(bad), InputError);
  bad = IKSettings{};
  bad.frame_primary = "no_such_frame";
  EXPECT_THROW(BimanualIK(m, bad), InputError);
}

}  // namespace
}  // namespace duet::ik
