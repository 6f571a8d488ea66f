// The run figures that say how a run went beyond pass/fail, from synthetic cycle records whose
// answers are known in closed form: the stabilizer's chatter (the torque's second difference), the
// relaxation per band axis, how far outside the band reference and plant went, and the verdict's
// note when a band claim fails in a run whose band was relaxed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "expect.hpp"
#include "run_metrics.hpp"
#include "stats.hpp"

namespace duet::app {
namespace {

using json = nlohmann::json;

MetricsSetup two_joints() {
  MetricsSetup s;
  s.scenario = "synthetic";
  s.mode = "constrained";
  s.joint_names = {"a", "b"};
  s.q_low = VectorXd::Constant(2, -1.0);
  s.q_high = VectorXd::Constant(2, 1.0);
  s.tau_max = (VectorXd(2) << 100.0, 10.0).finished();
  s.tolerance << 0.015, 0.015, 0.015, 0.035, 0.035, 0.035;
  return s;
}

CycleRecord record(int k) {
  CycleRecord r;
  r.k = k;
  r.t = (k + 1) * 1e-3;
  r.tau = VectorXd::Zero(2);
  r.q_ref = r.q_plant = VectorXd::Zero(2);
  r.saturated_joint.assign(2, 0);
  r.margin_ref = r.margin_plant = Vector6d::Constant(0.01);
  return r;
}

// the histogram's quantiles: within 0.5 % of the exact order statistic, and never outside the
// samples' own range (E2's tension, all within 3.002-3.28 N, once had a median of 2.996 N)
TEST(RunFigures, HistogramQuantilesLieWithinTheSamplesAndHalfABinOfTheTruth) {
  LogHistogram h;
  for (int i = 0; i < 1000; ++i) h.add(3.002 + 0.0001 * i);  // 3.002 .. 3.1019
  EXPECT_GE(h.quantile(0.5), 3.002);
  EXPECT_LE(h.quantile(0.5), 3.1019);
  EXPECT_GE(h.quantile(0.0), 3.002);
  EXPECT_LE(h.quantile(1.0), 3.1019 + 1e-12);
  LogHistogram u;
  for (int i = 1; i <= 10000; ++i) u.add(0.01 * i);  // 0.01 .. 100
  for (const double q : {0.1, 0.5, 0.9, 0.99}) {
    const double exact = 0.01 * std::ceil(q * 10000);
    EXPECT_NEAR(u.quantile(q), exact, 0.005 * exact) << q;
  }
}

TEST(RunFigures, ChatterIsTheRmsSecondDifferenceOfTheTorqueOverItsRating) {
  const FaultSpec faults;
  RunMetrics m(two_joints(), faults);
  // joint a: a smooth ramp (second difference 0); joint b: ±0.5 N·m alternating at the control rate,
  // whose second difference is ±2 N·m every cycle: RMS 2 N·m over τ_max 10 N·m = 0.2
  for (int k = 0; k < 1000; ++k) {
    CycleRecord r = record(k);
    r.tau << 0.01 * k, (k % 2 == 0 ? 0.5 : -0.5);
    m.add(r);
  }
  json s;
  m.write(s);
  EXPECT_NEAR(s["stabilizer"]["chatter"].get<double>(), 0.2, 1e-12);
  EXPECT_EQ(s["stabilizer"]["chatter_joint"], "b");
  // a smooth command everywhere: no chatter
  RunMetrics smooth(two_joints(), faults);
  for (int k = 0; k < 1000; ++k) {
    CycleRecord r = record(k);
    r.tau << 50.0 * std::sin(1e-3 * k), 5.0 * std::cos(2e-3 * k);
    smooth.add(r);
  }
  json s2;
  smooth.write(s2);
  EXPECT_LT(s2["stabilizer"]["chatter"].get<double>(), 1e-5);
}

TEST(RunFigures, RelaxationIsCountedPerBandAxisAndTheExcursionPerAxis) {
  const FaultSpec faults;
  RunMetrics m(two_joints(), faults);
  for (int k = 0; k < 100; ++k) {
    CycleRecord r = record(k);
    if (k >= 10 && k < 13) {  // three relaxed cycles on z, one of them also on rx
      r.outcome = ik::CycleOutcome::Relaxed;
      r.band_slack[2] = 0.1 * (k - 9);
      if (k == 11) r.band_slack[3] = -2.0;
      r.margin_ref[2] = -0.001 * (k - 9);  // the reference leaves the band on z by up to 3 mm
    }
    if (k == 50) r.margin_plant[4] = -0.002;  // the plant, 0.002 rad past the band on ry
    m.add(r);
  }
  json s;
  m.write(s);
  EXPECT_EQ(s["qp"]["relaxed_cycles"], 3);
  EXPECT_EQ(s["qp"]["relaxed_cycles_by_axis"], json({0, 0, 3, 1, 0, 0}));
  const json slack = s["qp"]["band_slack"]["max_abs"];
  EXPECT_NEAR(slack[2].get<double>(), 0.3, 1e-15);
  EXPECT_NEAR(slack[3].get<double>(), 2.0, 1e-15);
  const json out_ref = s["relative_error"]["reference"]["max_outside"];
  EXPECT_NEAR(out_ref[2].get<double>(), 0.003, 1e-15);
  for (int i : {0, 1, 3, 4, 5}) EXPECT_EQ(out_ref[i].get<double>(), 0.0) << i;  // never outside
  const json out_plant = s["relative_error"]["plant"]["max_outside"];
  EXPECT_NEAR(out_plant[4].get<double>(), 0.002 * 180.0 / M_PI, 1e-12);  // degrees, as relative_error

  // a band claim that fails says why: the relaxation, per axis
  Scenario sc;
  sc.expect.push_back({"samples_outside_band.reference == 0", "samples_outside_band.reference", "==", "", {0.0},
                       "synthetic:1:1"});
  s["samples_outside_band"]["reference"] = 3;
  EXPECT_FALSE(evaluate_expectations(sc, s));
  const std::string note = s["verdict"][0]["note"].get<std::string>();
  EXPECT_NE(note.find("relaxed on 3 infeasible cycles"), std::string::npos) << note;
  EXPECT_NE(note.find("the reference left it on z by up to 3 mm"), std::string::npos) << note;
  EXPECT_NE(note.find("(cycles with slack per row: z 3, rx 1)"), std::string::npos) << note;
  EXPECT_EQ(note.find("x by"), std::string::npos) << note;  // x never left the band
}

TEST(RunFigures, TorqueRowsRelaxedAreCountedWithTheirJointAndNamedInTheBandNote) {
  // four relaxed cycles: two move only the band (z), two also a T-N row, the second joint's by up to
  // 7 N·m; a solved cycle's zero slack (joint −1) counts nothing
  const FaultSpec faults;
  RunMetrics m(two_joints(), faults);
  for (int k = 0; k < 100; ++k) {
    CycleRecord r = record(k);
    if (k >= 20 && k < 24) {
      r.outcome = ik::CycleOutcome::Relaxed;
      r.band_slack[2] = 0.1;
      r.margin_ref[2] = -0.002;
      if (k >= 22) r.torque_slack = k == 22 ? 7.0 : 3.0, r.torque_slack_joint = k == 22 ? 1 : 0;
    }
    m.add(r);
  }
  json s;
  m.write(s);
  EXPECT_EQ(s["qp"]["relaxed_cycles"], 4);
  EXPECT_EQ(s["qp"]["torque_slack"]["cycles"], 2);
  EXPECT_DOUBLE_EQ(s["qp"]["torque_slack"]["max_abs"].get<double>(), 7.0);
  EXPECT_EQ(s["qp"]["torque_slack"]["joint"], two_joints().joint_names[1]);
  Scenario sc;
  sc.expect.push_back({"samples_outside_band.reference == 0", "samples_outside_band.reference", "==", "", {0.0},
                       "synthetic:1:1"});
  s["samples_outside_band"]["reference"] = 4;
  EXPECT_FALSE(evaluate_expectations(sc, s));
  const std::string note = s["verdict"][0]["note"].get<std::string>();
  EXPECT_NE(note.find("relaxed on 4 infeasible cycles"), std::string::npos) << note;
  EXPECT_NE(note.find("T-N rows moved on 2 of them, by up to 7 N m (" + two_joints().joint_names[1] + ")"),
            std::string::npos)
      << note;
}

TEST(RunFigures, AFailedPlantClaimOfARobotThatFellSaysSo) {
  const FaultSpec faults;
  RunMetrics m(two_joints(), faults);
  for (int k = 0; k < 100; ++k) {
    CycleRecord r = record(k);
    r.base_tilt = k < 60 ? 0.002 : 0.05 * (k - 59);  // upright, then falling from cycle 60
    if (k == 99) r.margin_plant[0] = -0.05;           // the hands 50 mm out of the band
    m.add(r);
  }
  json s;
  m.write(s);
  EXPECT_NEAR(s["base"]["max_tilt"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(s["base"]["max_tilt_time"].get<double>(), record(99).t, 1e-12);
  Scenario sc;
  sc.expect.push_back({"relative_error.plant.max_outside <= 0.001", "relative_error.plant.max_outside", "<=", "",
                       {0.001}, "synthetic:1:1"});
  sc.expect.push_back({"joint_limits.max_violation_reference <= 0", "joint_limits.max_violation_reference", "<=", "",
                       {0.0}, "synthetic:2:1"});
  EXPECT_FALSE(evaluate_expectations(sc, s));
  const std::string note = s["verdict"][0]["note"].get<std::string>();
  EXPECT_NE(note.find("the robot tipped over: its base leaned 2.00 rad"), std::string::npos) << note;
  EXPECT_TRUE(s["verdict"][1]["pass"].get<bool>());
  EXPECT_FALSE(s["verdict"][1].contains("note"));  // a claim about the reference that holds says nothing

  // rocked but standing (0.1 rad, as E1's 3 mm / 0.5° variant at 0.1 Hz): a failed plant claim
  // carries no such note
  RunMetrics upright(two_joints(), faults);
  for (int k = 0; k < 100; ++k) {
    CycleRecord r = record(k);
    r.base_tilt = 0.1;
    if (k == 99) r.margin_plant[0] = -0.05;
    upright.add(r);
  }
  json u;
  upright.write(u);
  EXPECT_FALSE(evaluate_expectations(sc, u));
  EXPECT_FALSE(u["verdict"][0].contains("note"));
}

TEST(RunFigures, AFallAfterRelaxedCyclesIsReportedWithTheRelaxation) {
  // infeasible cycles, then the robot falls: the failed plant claim names both
  const FaultSpec faults;
  RunMetrics m(two_joints(), faults);
  for (int k = 0; k < 100; ++k) {
    CycleRecord r = record(k);
    if (k >= 10 && k < 12) {
      r.outcome = ik::CycleOutcome::Relaxed;
      r.band_slack[1] = 0.5;
    }
    r.base_tilt = k < 60 ? 0.002 : 0.04 * (k - 59);
    if (k == 99) r.margin_plant[1] = -0.02;
    m.add(r);
  }
  json s;
  m.write(s);
  Scenario sc;
  sc.expect.push_back({"relative_error.plant.max_outside <= 0.001", "relative_error.plant.max_outside", "<=", "",
                       {0.001}, "synthetic:1:1"});
  EXPECT_FALSE(evaluate_expectations(sc, s));
  const std::string note = s["verdict"][0]["note"].get<std::string>();
  EXPECT_NE(note.find("the band was relaxed on 2 infeasible cycles"), std::string::npos) << note;
  EXPECT_NE(note.find("the robot tipped over: its base leaned 1.60 rad"), std::string::npos) << note;
}

}  // namespace
}  // namespace duet::app
