// The settings table (app/schema/settings_table.hpp): the key reference of docs/scenarios.md is the table's,
// every key can be given by --set and reaches its member, units and enums are converted once,
// ik.damper reaches the joint-limit damper (32)-(33), and the phase/duration check's tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "duet/error.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "expect.hpp"
#include "robot_setup.hpp"
#include "scenario.hpp"
#include "settings_table.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

const std::string kE1 = DUET_SOURCE_DIR "/scenarios/e1_tracking_constrained.yaml";
const std::string kBase = DUET_TEST_DATA_DIR "/bad_inputs/base.yaml";

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_of(const std::string& file, const std::vector<std::string>& sets) {
  try {
    load_scenario(file, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SettingsTable, TheReferenceInDocsScenariosIsTheTable) {
  // regenerate with: duet validate --keys-markdown, between the two markers
  const std::string doc = read_file(DUET_SOURCE_DIR "/docs/scenarios.md");
  const std::string begin = "<!-- settings-table:begin", end = "<!-- settings-table:end -->";
  const std::size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos) << "no '" << begin << "' marker in docs/scenarios.md";
  ASSERT_NE(b, std::string::npos) << "no '" << end << "' marker in docs/scenarios.md";
  const std::size_t from = doc.find('\n', a) + 1;
  ASSERT_LT(from, b);
  EXPECT_EQ(doc.substr(from, b - from), settings_markdown())
      << "docs/scenarios.md's key table differs from app/schema/settings_table.cpp: replace it by the output of "
         "`duet validate --keys-markdown`";
}

TEST(SettingsTable, EveryKeyIsInTheResolvedScenarioAndCanBeSetToItsValue) {
  const Scenario s = load_scenario(kE1);
  const std::string resolved = s.resolved_yaml();
  const YAML::Node root = YAML::Load(resolved);
  for (const Setting& st : settings_table()) {
    if (!st.alias_of.empty()) continue;  // an alias is written under the key it stands for
    YAML::Node n;
    n.reset(root);
    std::istringstream parts(st.key);
    for (std::string p; std::getline(parts, p, '.');) {
      const YAML::Node& cur = n;
      const YAML::Node next = cur[p];
      ASSERT_TRUE(next.IsDefined()) << st.key << " is not in the resolved scenario";
      n.reset(next);
    }
    YAML::Emitter value;
    value.SetDoublePrecision(17);
    value << YAML::Flow << n;
    // --set KEY=its own value changes nothing
    const Scenario again = load_scenario(kE1, {st.key + "=" + value.c_str()});
    EXPECT_EQ(again.resolved_yaml(), resolved) << "--set " << st.key << "=" << value.c_str();
  }
}

TEST(SettingsTable, EveryShippedScenarioReadsBackFromItsResolvedYaml) {
  const fs::path copy = fs::temp_directory_path() / "duet_resolved_settings.yaml";
  for (const auto& e : fs::directory_iterator(DUET_SOURCE_DIR "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    for (const std::vector<std::string>& sets :
         {std::vector<std::string>{}, {"ik.relative_target={position: [0.1, -0.2, 0.3], orientation_deg: [10, -20, 30]}"}}) {
      const Scenario a = load_scenario(e.path().string(), sets);
      std::ofstream(copy) << a.resolved_yaml();
      const Scenario b = load_scenario(copy.string());
      EXPECT_EQ(b.resolved_yaml(), a.resolved_yaml()) << e.path();
      ASSERT_EQ(b.ik.relative_target.has_value(), a.ik.relative_target.has_value());
      if (a.ik.relative_target) EXPECT_TRUE(b.ik.relative_target->isApprox(*a.ik.relative_target, 1e-12));
    }
  }
  fs::remove(copy);
}

TEST(SettingsTable, KeysReachCoresSettingsInItsUnits) {
  const Scenario s = load_scenario(kBase, {"control.dt=0.002", "ik.tolerance.orientation_deg=[1, 2, 3]",
                                           "ik.joint_limits.qdd_max=150", "ik.torque_speed.knee=0.4",
                                           "ik.slack_weight=1e5", "ik.hold_damping=5", "ik.band_margin=2e-5",
                                           "ik.posture.kp=9", "ik.posture.kd=6", "ik.qp.max_iterations=77",
                                           "ik.qp.float_scan=false", "ik.drift=numerical", "ik.mode=task",
                                           "ik.torque_speed.include_bias=false", "ik.weights.task=2",
                                           "ik.balance.margin=0.01", "ik.balance.support=[0.3, 0, 0, 0.2, -0.1, 0, 0, -0.2]"});
  EXPECT_EQ(s.ik.dt, 0.002);
  EXPECT_EQ(s.ik.balance.margin, 0.01);
  EXPECT_EQ(s.ik.balance.support(0, 0), 0.3);   // vertex 0's x
  EXPECT_EQ(s.ik.balance.support(1, 1), 0.2);   // vertex 1's y
  EXPECT_EQ(s.ik.balance.support(0, 2), -0.1);  // vertex 2's x
  EXPECT_EQ(s.ik.balance.support(1, 3), -0.2);  // vertex 3's y
  EXPECT_DOUBLE_EQ(s.ik.delta_d[3], 1.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(s.ik.delta_d[5], 3.0 * M_PI / 180.0);
  EXPECT_EQ(s.ik.delta_d[0], 0.015);  // position untouched
  EXPECT_EQ(s.ik.qdd_max, 150.0);
  EXPECT_EQ(s.ik.tn_knee, 0.4);
  EXPECT_EQ(s.ik.slack_weight, 1e5);
  EXPECT_EQ(s.ik.hold_damping, 5.0);
  EXPECT_EQ(s.ik.band_margin, Vector6d::Constant(2e-5));
  EXPECT_EQ(s.ik.posture_kp, 9.0);
  EXPECT_EQ(s.ik.posture_kd, 6.0);
  EXPECT_EQ(s.ik.qp.max_iterations, 77);
  EXPECT_FALSE(s.ik.qp.float_scan);
  EXPECT_EQ(s.ik.drift, ik::DriftMethod::Numerical);
  EXPECT_EQ(s.ik.mode, ik::Mode::Task);
  EXPECT_FALSE(s.ik.torque_include_h);
  EXPECT_EQ(s.ik.W1_primary, Vector6d::Constant(2.0));
  EXPECT_EQ(s.ik.W1_secondary, Vector6d::Constant(2.0));  // follows the primary's
  EXPECT_EQ(load_scenario(kBase, {"ik.weights.task=2", "ik.weights.task_secondary=3"}).ik.W1_secondary,
            Vector6d::Constant(3.0));
  // qdd_max: `off` is no cap, and the resolved scenario says so
  const Scenario off = load_scenario(kBase, {"ik.joint_limits.qdd_max=off"});
  EXPECT_TRUE(std::isinf(off.ik.qdd_max));
  EXPECT_NE(off.resolved_yaml().find("qdd_max: off"), std::string::npos);
  EXPECT_NE(error_of(kBase, {"ik.joint_limits.qdd_max=.inf"}).find("'.inf' is not a number (expected a number in [0.001, 1000000]), or off"), std::string::npos);
}

// ik.tracking_margin / stabilizer.omega joins ik.band_margin in the IK the run builds (the resolved
// scenario keeps the two apart); a margin of half the tolerance or more is refused, naming the key
TEST(SettingsTable, TheTrackingMarginOverOmegaJoinsTheBandMargin) {
  const Scenario s = load_scenario(kBase, {"stabilizer.omega=40", "ik.band_margin=2e-5",
                                           "ik.tracking_margin=[0.004, 0, 0, 0.08, 0, 0.04]"});
  EXPECT_EQ(s.ik.band_margin, Vector6d::Constant(2e-5));
  Vector6d expected = Vector6d::Constant(2e-5);
  expected[0] += 0.004 / 40.0;
  expected[3] += 0.08 / 40.0;
  expected[5] += 0.04 / 40.0;
  const RobotSetup robot = RobotSetup::load(s.urdf, s.mjcf, s.home);
  const ik::BimanualIK ik(robot.model, s.ik_settings());
  EXPECT_EQ(ik.settings().band_margin, expected);
  EXPECT_EQ(load_scenario(kBase, {}).ik_settings().band_margin, load_scenario(kBase, {}).ik.band_margin);
  // 0.3 rad/s over 30 rad/s and the numeric 1e-5 rad: 0.5735 deg, over half of 1 deg
  EXPECT_NE(error_of(kBase, {"stabilizer.omega=30", "ik.tolerance.orientation_deg=1", "ik.tracking_margin=[0, 0, 0, 0, 0.3, 0]"})
                .find("key 'ik.tracking_margin': on ry the band's rows would keep 0.5735"),
            std::string::npos);
  EXPECT_EQ(error_of(kBase, {"stabilizer.omega=30", "ik.tolerance.orientation_deg=1.2", "ik.tracking_margin=[0, 0, 0, 0, 0.3, 0]"}), "");
}

// the band's and the joint limits' ω_n at most the slowest stabilizer loop's ω / ik.damper.stabilizer_ratio
// in the IK the run builds; the scenario (and its resolved YAML) keeps the file's ω_n
TEST(SettingsTable, TheDampersBrakeNoFasterThanTheSlowestStabilizerLoop) {
  // the IK's (band, joint limits) ω_n with Table II's ω_n = 20 in the file and `sets` after it
  const auto omega_n = [](std::vector<std::string> sets) {
    sets.insert(sets.begin(), "ik.damper.omega_n=20");
    const ik::IKSettings s = load_scenario(kBase, sets).ik_settings();
    return std::pair{s.omega_n, s.joint_omega_n};
  };
  EXPECT_EQ(omega_n({"stabilizer.omega=100", "stabilizer.omega_torso=60"}), std::pair(20.0, 20.0));  // 60 / 3
  EXPECT_EQ(omega_n({"stabilizer.omega=30", "stabilizer.omega_torso=60"}), std::pair(10.0, 10.0));
  EXPECT_EQ(omega_n({"stabilizer.omega=100", "stabilizer.omega_torso=45"}), std::pair(15.0, 15.0));
  EXPECT_EQ(omega_n({"stabilizer.omega=30", "ik.damper.stabilizer_ratio=2"}), std::pair(15.0, 15.0));
  EXPECT_EQ(omega_n({"stabilizer.omega=30", "ik.damper.stabilizer_ratio=off"}), std::pair(20.0, 20.0));
  // a loop at ω = 0 feeds nothing back and bounds nothing; a slower joint-limit damper stays as given
  EXPECT_EQ(omega_n({"stabilizer.omega=0", "stabilizer.omega_torso=36"}), std::pair(12.0, 12.0));
  EXPECT_EQ(omega_n({"stabilizer.omega=0", "stabilizer.omega_torso=0"}), std::pair(20.0, 20.0));
  EXPECT_EQ(omega_n({"stabilizer.omega=30", "ik.joint_limits.omega_n=5"}), std::pair(10.0, 5.0));
  const Scenario s = load_scenario(kBase, {"ik.damper.omega_n=20", "stabilizer.omega=30"});
  EXPECT_EQ(s.ik.omega_n, 20.0);
  EXPECT_NE(s.resolved_yaml().find("omega_n: 20"), std::string::npos);
  EXPECT_NE(error_of(kBase, {"ik.damper.stabilizer_ratio=0.5"}).find("key 'ik.damper.stabilizer_ratio'"), std::string::npos);
}

// the fuzzer's dictionary (tests/fuzz/fuzz_scenario.dict) names every part of every key, so that
// libFuzzer reaches each setting's reader without guessing its name
TEST(SettingsTable, TheFuzzDictionaryNamesEveryKey) {
  const std::string dict = read_file(DUET_TEST_DATA_DIR "/../fuzz/fuzz_scenario.dict");
  ASSERT_FALSE(dict.empty());
  for (const Setting& st : settings_table()) {
    std::stringstream parts(st.key);
    for (std::string part; std::getline(parts, part, '.');)
      EXPECT_NE(dict.find("\"" + part + ": \""), std::string::npos) << st.key << ": no \"" << part << ": \" in the dictionary";
  }
}

TEST(SettingsTable, DefaultsAreCoresButTheScenariosHeadroomAndMargin) {
  const Scenario s = load_scenario(kBase);
  const ik::IKSettings core;
  EXPECT_EQ(core.tn_headroom, 0.0);
  EXPECT_EQ(s.ik.tn_headroom, 0.15);
  EXPECT_EQ(core.joint_limit_margin, 0.0);
  EXPECT_EQ(s.ik.joint_limit_margin, 0.002);
  ik::IKSettings same = s.ik;
  same.tn_headroom = core.tn_headroom;
  EXPECT_EQ(same.omega_n, core.omega_n);
  EXPECT_EQ(same.delta_d, core.delta_d);
  EXPECT_EQ(same.K, core.K);
  EXPECT_EQ(same.W1_primary, core.W1_primary);
  EXPECT_EQ(same.spring_k, core.spring_k);
  EXPECT_EQ(same.joint_omega_n, core.joint_omega_n);
  EXPECT_EQ(same.qdd_max, core.qdd_max);
  EXPECT_EQ(same.tn_knee, core.tn_knee);
  EXPECT_EQ(same.slack_weight, core.slack_weight);
}

TEST(SettingsTable, EnumsAreParsedOnceIncludingAPhasesMode) {
  const Scenario s = load_scenario(kBase, {"phases.1.mode=task"});
  ASSERT_TRUE(s.phases[1].mode);
  EXPECT_EQ(*s.phases[1].mode, ik::Mode::Task);
  EXPECT_EQ(s.ik.mode, ik::Mode::Constrained);
  EXPECT_NE(error_of(kBase, {"phases.1.mode=relaxed"}).find("key 'phases.1.mode': 'relaxed' is not one of: task | constrained"),
            std::string::npos);
}

// ik.method and its alias ik.mode set one member: the file gives one of them, a --set of either
// replaces the file's, and the resolved scenario writes ik.method alone (task as weighted)
TEST(SettingsTable, MethodAndItsAliasModeSetTheSameMember) {
  EXPECT_EQ(load_scenario(kBase).ik.mode, ik::Mode::Constrained);  // the file says mode: constrained
  EXPECT_EQ(load_scenario(kBase, {"ik.mode=task"}).ik.mode, ik::Mode::Task);
  for (const auto& [name, mode] : method_names()) {
    const Scenario s = load_scenario(kBase, {"ik.method=" + std::string(name)});
    EXPECT_EQ(s.ik.mode, mode) << name;
    const YAML::Node ik = YAML::Load(s.resolved_yaml())["ik"];
    EXPECT_EQ(ik["method"].as<std::string>(), name);
    EXPECT_FALSE(ik["mode"].IsDefined());
    EXPECT_EQ(ik::method_name(mode), name);
  }
  EXPECT_NE(error_of(kBase, {"ik.method=weighted", "ik.mode=task"}).find("'ik.mode' is another name of 'ik.method'"),
            std::string::npos);
  EXPECT_NE(error_of(kBase, {"ik.method=task"}).find("'task' is not one of: constrained | weighted"), std::string::npos);
}

TEST(JointLimitDamper, FollowsIkDamperUnlessGivenItself) {
  const Scenario s = load_scenario(kBase, {"ik.damper.omega_n=10", "ik.damper.xi=1.5"});
  EXPECT_EQ(s.ik.joint_omega_n, 10.0);
  EXPECT_EQ(s.ik.joint_xi, 1.5);
  const Scenario own = load_scenario(kBase, {"ik.damper.omega_n=10", "ik.joint_limits.omega_n=30"});
  EXPECT_EQ(own.ik.omega_n, 10.0);
  EXPECT_EQ(own.ik.joint_omega_n, 30.0);
  EXPECT_EQ(own.ik.joint_xi, 1.0);
}

TEST(JointLimitDamper, IkDamperOmegaNReachesTheBoundsOfEquations32And33) {
  // the IK built from the scenario bounds q̈ by the damper (32)-(33) with the scenario's ω_n, ξ:
  // ω_n²(q_low − q) − 2ξω_n q̇ ≤ q̈ ≤ ω_n²(q_high − q) − 2ξω_n q̇ (no look-ahead, no |q̈| cap)
  const double w = 10.0, xi = 1.5;
  const Scenario s = load_scenario(kBase, {"ik.damper.omega_n=10", "ik.damper.xi=1.5", "ik.lookahead=false",
                                           "ik.joint_limits.qdd_max=off"});
  const RobotSetup robot = RobotSetup::load(s.urdf, s.mjcf, s.home);
  const RobotModel& m = robot.model;
  ik::BimanualIK ik(m, s.ik);
  VectorXd q0 = robot.q_home_qp;
  q0[4] = m.q_low()[4] + 0.02;  // r_shoulder_pitch near its lower limit
  ik.reset(q0);
  ik::HandTargets targets;
  targets.X_des_primary = ik.X_ref_primary();
  targets.X_des_primary.translation().x() += 0.05;
  targets.X_des_secondary = ik.X_ref_secondary();
  ik.step(targets);  // the reference moves: q̇ ≠ 0 at the next cycle
  const VectorXd q = ik.q_ref(), qd = ik.qd_ref();
  ASSERT_GT(qd.cwiseAbs().maxCoeff(), 1e-6);
  ik.step(targets);
  const int n = m.nv();
  // about the limits moved inward by the scenario's margin (2 mrad)
  const double margin = s.ik.joint_limit_margin;
  EXPECT_EQ(margin, 0.002);
  const VectorXd lower = w * w * (m.q_low().array() + margin - q.array()).matrix() - 2 * xi * w * qd;
  const VectorXd upper = w * w * (m.q_high().array() - margin - q.array()).matrix() - 2 * xi * w * qd;
  EXPECT_LT((ik.problem().lb.head(n) - lower).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((ik.problem().ub.head(n) - upper).cwiseAbs().maxCoeff(), 1e-9);
  // the core default (20 rad/s, 1) would give other bounds: the test tells them apart
  const VectorXd lower_default = 400.0 * (m.q_low() - q) - 40.0 * qd;
  EXPECT_GT((ik.problem().lb.head(n) - lower_default).cwiseAbs().maxCoeff(), 1.0);
}

// duration 3; the first phase lasts `first`, then the last phase (named "track")
std::string phase_error(const std::string& first) {
  const fs::path file = fs::temp_directory_path() / "duet_phase_end.yaml";
  std::ofstream(file) << "duration: 3\nphases:\n  - {name: approach, duration: " << first
                      << ", primary: hold}\n  - {name: track, primary: hold}\n";
  const std::string e = error_of(file.string(), {});
  fs::remove(file);
  return e;
}

TEST(PhaseTiming, APhaseEndingAtTheDurationLeavesTheLastNoTime) {
  const std::string at = phase_error("3");
  EXPECT_NE(at.find("key 'phases.0.duration': phases end at 3 s, the scenario's duration: the last phase ('track') would get no time"),
            std::string::npos)
      << at;
  // within 1e-9 s of the duration, on either side, is the same time
  EXPECT_NE(phase_error("3.0000000005").find("the last phase ('track') would get no time"), std::string::npos);
  EXPECT_NE(phase_error("2.9999999995").find("the last phase ('track') would get no time"), std::string::npos);
  // past it: the message says past, in plain seconds
  EXPECT_NE(phase_error("3.25").find("phases end at 3.25 s, past the scenario's duration 3 s"), std::string::npos);
  EXPECT_NE(phase_error("3.000000002").find("past the scenario's duration 3 s"), std::string::npos);
  // before it, but by less than the shortest phase (1 ms): the last phase would be shorter than any
  // phase may be
  EXPECT_NE(phase_error("2.999999998").find("leaving the last phase ('track') 2e-09 s of the scenario's 3 s, less than the shortest phase (0.001 s)"),
            std::string::npos)
      << phase_error("2.999999998");
  EXPECT_NE(phase_error("2.9995").find("less than the shortest phase"), std::string::npos);
  // before it by the shortest phase or more: valid, the last phase runs the rest
  EXPECT_EQ(phase_error("2.999"), "");
  EXPECT_EQ(phase_error("2.5"), "");
  EXPECT_NEAR(load_scenario(kBase, {"duration=3", "phases.0.duration=2.999"}).phases.back().duration, 1e-3, 1e-12);
}

TEST(PhaseTiming, RoundedSumsOfDurationsAreTheTimesTheyName) {
  // 0.1 + 0.2 = 0.30000000000000004 > 0.3: ends at the duration, not past it
  const fs::path file = fs::temp_directory_path() / "duet_phase_sum.yaml";
  std::ofstream(file) << "duration: 0.3\nphases:\n  - {duration: 0.1}\n  - {duration: 0.2}\n  - {name: last}\n";
  const std::string e = error_of(file.string(), {});
  fs::remove(file);
  EXPECT_NE(e.find("key 'phases.1.duration': phases end at 0.3 s, the scenario's duration: the last phase ('last') would get no time"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace duet::app
