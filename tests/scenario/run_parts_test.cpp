// The parts of a run on their own: the log table's header and rows agree and put each value under
// its name; the phase clock switches at the phases' start times; the run metrics count the band on
// synthetic records and write every figure an expect: line may name.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "expect.hpp"
#include "log_columns.hpp"
#include "phases.hpp"
#include "run_metrics.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  return cells;
}

CycleRecord record_for(int joints) {
  CycleRecord r;
  r.tau = VectorXd::LinSpaced(joints, 1.0, joints);  // 1, 2, ..., joints
  r.q_ref = VectorXd::Zero(joints);
  r.q_plant = VectorXd::Zero(joints);
  r.saturated_joint.assign(static_cast<std::size_t>(joints), 0);
  return r;
}

// header and row of a log of one record, as cells
std::pair<std::vector<std::string>, std::vector<std::string>> log_one(const LogLayout& layout, const CycleRecord& r) {
  const fs::path file = fs::temp_directory_path() / ("duet_run_parts_" + std::to_string(::getpid()) + ".csv");
  {
    RunLog log;
    log.open(file.string(), layout);
    EXPECT_TRUE(log.write(r));
    EXPECT_TRUE(log.flush());
  }
  std::ifstream in(file);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  fs::remove(file);
  return {split(header), split(row)};
}

std::string cell(const std::pair<std::vector<std::string>, std::vector<std::string>>& log, const std::string& name) {
  for (std::size_t i = 0; i < log.first.size(); ++i)
    if (log.first[i] == name) return i < log.second.size() ? log.second[i] : "(missing)";
  return "(no column)";
}

TEST(LogColumns, EveryRowHasTheHeadersCellsInEveryLayout) {
  const std::vector<std::string> joints{"a", "b", "c"};
  for (const bool timing : {false, true})
    for (const bool object : {false, true}) {
      const auto log = log_one({joints, timing, object}, record_for(3));
      // t, phase, 10 groups of six, 4 QP figures, the band's six slacks and T-N's, fault and reaction, the base's
      // tilt, τ, the timing and the object
      const std::size_t expected = 2 + 60 + 4 + 6 + 1 + 2 + 1 + 3 + (timing ? 2 : 0) + (object ? 7 : 0);
      EXPECT_EQ(log.first.size(), expected) << timing << object;
      EXPECT_EQ(log.second.size(), log.first.size()) << timing << object;
      std::size_t names = 0;
      for (const LogColumns& c : log_columns({joints, timing, object})) names += c.names.size();
      EXPECT_EQ(names, expected);
    }
}

TEST(LogColumns, EachValueLandsUnderItsName) {
  CycleRecord r = record_for(3);
  r.t = 0.25;
  r.phase = 2;
  r.X_des_B.translation() = Vector3d(0.5, -0.125, 1.5);
  r.margin_plant[4] = -0.0625;
  r.fault = kFaultDropped | kFaultPush;
  r.reaction = Reaction::hold_last;
  r.iterations = 7;
  r.band_slack[2] = 0.375;
  r.object.force = 12.5;
  r.object.torn = true;
  const auto log = log_one({{"a", "b", "c"}, false, true}, r);
  EXPECT_EQ(cell(log, "t"), "0.25");
  EXPECT_EQ(cell(log, "phase"), "2");
  EXPECT_EQ(cell(log, "des_l_y"), "-0.125");
  EXPECT_EQ(cell(log, "des_l_z"), "1.5");
  EXPECT_EQ(cell(log, "margin_plant_ry"), "-0.0625");
  EXPECT_EQ(cell(log, "fault"), "5");
  EXPECT_EQ(cell(log, "reaction"), "1");
  EXPECT_EQ(cell(log, "qp_iterations"), "7");
  EXPECT_EQ(cell(log, "slack_z"), "0.375");
  EXPECT_EQ(cell(log, "slack_rx"), "0");
  EXPECT_EQ(cell(log, "tau_b"), "2");
  EXPECT_EQ(cell(log, "obj_force"), "12.5");
  EXPECT_EQ(cell(log, "obj_torn"), "1");
}

TEST(LogColumns, ASkippedCycleCarriesNoQpFigures) {
  CycleRecord r = record_for(2);
  r.skipped = true;
  r.iterations = 9;
  r.active = 4;
  r.qp_status = qp::Status::Optimal;
  r.solve_us = 3.5;
  const auto log = log_one({{"a", "b"}, true, false}, r);
  EXPECT_EQ(cell(log, "qp_status"), "-1");
  EXPECT_EQ(cell(log, "outcome"), "-1");
  EXPECT_EQ(cell(log, "qp_iterations"), "0");
  EXPECT_EQ(cell(log, "qp_active"), "-1");
  EXPECT_EQ(cell(log, "qp_solve_us"), "0");
}

std::vector<PhaseSpec> phases_starting_at(const std::vector<double>& starts) {
  std::vector<PhaseSpec> phases(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) phases[i].start = starts[i];
  return phases;
}

// the phases entered at t, in order
std::vector<std::size_t> enter_at(PhaseClock& clock, double t) {
  std::vector<std::size_t> entered;
  while (clock.entry_due(t)) {
    clock.enter_next();
    entered.push_back(clock.index());
  }
  return entered;
}

TEST(PhaseClock, EntersEachPhaseAtItsStartAndPhasesOfOneInstantInOrder) {
  const std::vector<PhaseSpec> phases = phases_starting_at({0.0, 1.0, 1.0, 2.5});
  PhaseClock clock(phases);
  EXPECT_EQ(enter_at(clock, 0.0), (std::vector<std::size_t>{0}));
  EXPECT_EQ(enter_at(clock, 0.001), (std::vector<std::size_t>{}));
  EXPECT_EQ(enter_at(clock, 0.999), (std::vector<std::size_t>{}));
  EXPECT_DOUBLE_EQ(clock.time_in_phase(0.999), 0.999);
  // within 1e-12 s of the start counts as reached (k dt is not exactly the start)
  EXPECT_EQ(enter_at(clock, 1.0 - 1e-13), (std::vector<std::size_t>{1, 2}));
  EXPECT_NEAR(clock.time_in_phase(1.5), 0.5, 1e-15);
  EXPECT_EQ(enter_at(clock, 2.4999), (std::vector<std::size_t>{}));
  EXPECT_EQ(enter_at(clock, 2.5), (std::vector<std::size_t>{3}));
  EXPECT_EQ(enter_at(clock, 100.0), (std::vector<std::size_t>{}));  // the last phase runs to the end
  EXPECT_EQ(clock.index(), 3u);
}

TEST(PhaseClock, ALateFirstCallStillEntersThePhasesInOrder) {
  const std::vector<PhaseSpec> phases = phases_starting_at({0.0, 1.0, 2.0});
  PhaseClock clock(phases);
  EXPECT_EQ(enter_at(clock, 1.5), (std::vector<std::size_t>{0, 1}));
}

MetricsSetup two_joints() {
  MetricsSetup m;
  m.scenario = "synthetic";
  m.mode = "constrained";
  m.dt = 0.01;
  m.joint_names = {"j0", "j1"};
  m.q_low = Eigen::Vector2d(-1.0, -2.0);
  m.q_high = Eigen::Vector2d(1.0, 2.0);
  m.tolerance << 0.01, 0.01, 0.01, 0.02, 0.02, 0.02;
  return m;
}

double figure(const nlohmann::json& summary, const std::string& name) {
  const nlohmann::json* f = find_figure(summary, name);
  if (!f) ADD_FAILURE() << "no " << name;
  return f && f->is_number() ? f->get<double>() : std::nan("");
}

TEST(RunMetrics, CountsTheBandOnlyWhileBimanualIsOn) {
  const FaultSpec no_faults;
  RunMetrics m(two_joints(), no_faults);
  for (int k = 0; k < 10; ++k) {
    CycleRecord r = record_for(2);
    r.k = k;
    r.t = 0.01 * (k + 1);
    r.bimanual = k < 8;
    r.margin_ref.setConstant(0.001);
    r.margin_plant.setConstant(0.001);
    if (k == 1 || k == 3 || k == 5 || k == 9) r.margin_ref[k % 6] = -1e-6;  // k = 9: bimanual off
    if (k == 2) r.margin_plant[5] = -0.5;
    r.err_ref[0] = k < 8 ? 0.001 * k : 1.0;  // the largest while on: 7 mm
    r.err_plant[3] = -0.002 * k;
    r.q_ref[1] = k == 4 ? 2.25 : 0.0;        // 0.25 past j1's upper limit
    r.q_plant[0] = k == 6 ? -1.125 : 0.0;    // 0.125 past j0's lower limit
    r.X_A.translation().x() = k == 0 ? 0.3 : 0.0;  // tracking error 0.3 m in one cycle of ten
    m.add(r);
  }
  m.finish(0.5, 0.6, false, nullptr);
  nlohmann::json s;
  m.write(s);
  EXPECT_EQ(figure(s, "cycles"), 10);
  EXPECT_DOUBLE_EQ(figure(s, "duration_s"), 0.1);
  EXPECT_DOUBLE_EQ(figure(s, "realtime_factor"), 0.2);
  EXPECT_DOUBLE_EQ(figure(s, "cpu_s"), 0.6);
  EXPECT_EQ(figure(s, "samples_outside_band.reference"), 3);
  EXPECT_EQ(figure(s, "samples_outside_band.plant"), 1);
  EXPECT_DOUBLE_EQ(s["relative_error"]["reference"]["max_abs"][0].get<double>(), 0.007);
  EXPECT_NEAR(s["relative_error"]["plant"]["max_abs"][3].get<double>(), 0.014 * 180.0 / M_PI, 1e-12);  // deg
  EXPECT_NEAR(s["tolerance"][3].get<double>(), 0.02 * 180.0 / M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(figure(s, "joint_limits.max_violation_reference"), 0.25);
  EXPECT_DOUBLE_EQ(figure(s, "joint_limits.max_violation_plant"), 0.125);
  EXPECT_NEAR(figure(s, "tracking.primary_rms_position"), std::sqrt(0.09 / 10.0), 1e-15);
  EXPECT_EQ(find_figure(s, "faults"), nullptr);  // no faults: no faults group
  EXPECT_EQ(find_figure(s, "object"), nullptr);
}

TEST(RunMetrics, TheQpFiguresComeFromSolvedCyclesAndAFailedCycleCountsOnlyItsFaults) {
  FaultSpec faults;
  faults.latency = 1;
  RunMetrics m(two_joints(), faults);
  CycleRecord r = record_for(2);
  r.iterations = 5;
  r.outcome = ik::CycleOutcome::Relaxed;
  m.add(r);  // solved, relaxed
  r.iterations = 40;
  r.skipped = true;
  r.fault = kFaultSkipped;
  m.add(r);  // no controller: none of its report
  r.skipped = false;
  r.reaction = Reaction::safe_hold;
  r.fault = kFaultNonFinite;
  m.add(r);  // the IK held: none of its report
  r.reaction = Reaction::none;
  r.fault = kFaultDropped | kFaultWeakClamp;
  r.complete = false;
  m.add(r);  // failed: its faults only
  m.finish(1.0, 1.1, true, nullptr);
  nlohmann::json s;
  m.write(s);
  EXPECT_EQ(figure(s, "cycles"), 3);
  EXPECT_EQ(figure(s, "qp.max_iterations"), 5);
  EXPECT_EQ(figure(s, "qp.relaxed_cycles"), 1);
  EXPECT_EQ(figure(s, "qp.infeasible_cycles"), 1);
  EXPECT_EQ(figure(s, "faults.skipped_cycles"), 1);
  EXPECT_EQ(figure(s, "faults.safe_hold_cycles"), 1);
  EXPECT_EQ(figure(s, "faults.nonfinite_readings"), 1);
  EXPECT_EQ(figure(s, "faults.dropped_packets"), 1);
  EXPECT_EQ(figure(s, "faults.weak_actuator_clamped_cycles"), 1);
  EXPECT_EQ(figure(s, "faults.latency_cycles"), 1);
  EXPECT_EQ(s["interrupted"], true);
}

TEST(RunMetrics, WritesEveryFigureAnExpectLineMayNameWithAnObjectAndFaults) {
  FaultSpec faults;
  faults.pushes.push_back(Push{sim::Hand::left, Vector3d(0, 0, 2), 0.0, 0.01});
  MetricsSetup setup = two_joints();
  setup.object_type = "boxes";
  setup.spring_f[2] = -10.0;
  setup.self_collision_pairs = {"chest/r_hand", "r_forearm/l_forearm"};
  setup.self_collision_safety_distance = 0.02;
  RunMetrics m(setup, faults);
  CycleRecord r = record_for(2);
  r.has_object = true;
  r.measure = true;
  r.spring_f = setup.spring_f;
  r.has_self_collision = true;
  // three cycles: the reference closest in the second (pair 1), the plant in the third (pair 0, touching)
  const double d_ref[] = {0.05, 0.015, 0.03}, d_plant[] = {0.04, 0.02, -0.001};
  const int contacts[] = {0, 0, 2}, rows[] = {1, 3, 2};
  for (int k = 0; k < 3; ++k) {
    r.object.force = std::vector<double>{8.0, 10.0, 11.0}[static_cast<std::size_t>(k)];
    r.t = 0.001 * (k + 1);
    r.self_collision = {d_ref[k], d_plant[k], k == 1 ? 1 : 0, k == 2 ? 0 : 1, contacts[k], rows[k], {}, {}};
    m.add(r);
  }
  m.finish(1.0, 1.1, false, &r.object);
  nlohmann::json s;
  m.write(s);
  for (const std::string& name : summary_metrics()) EXPECT_NE(find_figure(s, name), nullptr) << name;
  EXPECT_DOUBLE_EQ(figure(s, "object.force.commanded"), 10.0);
  EXPECT_DOUBLE_EQ(figure(s, "object.force.measured.min"), 8.0);
  EXPECT_NEAR(figure(s, "object.force.measured.mean"), (8.0 + 10.0 + 11.0) / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(figure(s, "object.force.relative_error.max_abs"), 0.2);
  EXPECT_EQ(s["faults"]["pushes"].size(), 1u);
  EXPECT_EQ(s["object"]["type"], "boxes");
  EXPECT_DOUBLE_EQ(figure(s, "self_collision.min_distance.reference"), 0.015);
  EXPECT_DOUBLE_EQ(figure(s, "self_collision.min_distance.plant"), -0.001);
  EXPECT_EQ(s["self_collision"]["closest_pair"]["reference"], "r_forearm/l_forearm");
  EXPECT_EQ(s["self_collision"]["closest_pair"]["plant"], "chest/r_hand");
  EXPECT_DOUBLE_EQ(figure(s, "self_collision.closest_time.reference"), 0.002);
  EXPECT_DOUBLE_EQ(figure(s, "self_collision.closest_time.plant"), 0.003);
  EXPECT_EQ(figure(s, "self_collision.contact_cycles"), 1);
  EXPECT_EQ(figure(s, "self_collision.reference_samples_below_safety"), 1);
  EXPECT_EQ(figure(s, "self_collision.max_rows"), 3);
}

}  // namespace
}  // namespace duet::app
