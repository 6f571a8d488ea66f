// Run-time faults (app/runtime/faults.hpp, the section app/schema/fault_spec.hpp, docs/faults.md):
// the sensor channel's latency, packet loss, noise and non-finite bursts against their definitions;
// the weak actuator's curve; a push's generalized force against MuJoCo's own mj_applyFT at the hand
// frame; the push monitor; strict reading.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "duet/actuator.hpp"
#include "duet/error.hpp"
#include "duet/sim/plant.hpp"
#include "faults.hpp"
#include "home_pose.hpp"
#include "push_monitor.hpp"
#include "yaml_reader.hpp"

namespace duet::app {
namespace {

const std::vector<std::string> kJoints{"torso_yaw", "r_shoulder_pitch", "r_wrist_pitch"};

FaultSpec parse(const std::string& text, double duration = 100.0) {
  const YamlReader r = YamlReader::from_string(text, "faults.yaml");
  return read_faults(r, r.root()["faults"], kJoints, duration);
}

std::string parse_error(const std::string& text) {
  try {
    parse(text, 10.0);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SensorChannel, LatencyDelaysTheReadingByWholeCycles) {
  FaultSpec f;
  f.latency = 3;
  SensorChannel ch(f, kJoints, 1, 1e-3);
  VectorXd q(3), qd(3);
  for (int k = 0; k < 20; ++k) {
    const VectorXd truth = VectorXd::Constant(3, k), truth_d = VectorXd::Constant(3, -k);
    EXPECT_EQ(ch.read(k, truth, truth_d, q, qd), 0u);
    EXPECT_EQ(q[0], std::max(0, k - 3)) << "cycle " << k;  // before 3 cycles: the first reading
    EXPECT_EQ(qd[2], -std::max(0, k - 3));
  }
}

TEST(SensorChannel, LostPacketsHoldTheLastReadingAtTheirRate) {
  FaultSpec f;
  f.drop_rate = 0.3;
  SensorChannel ch(f, kJoints, 7, 1e-3);
  VectorXd q(3), qd(3);
  const int n = 100000;
  int dropped = 0;
  double previous = -1.0;
  for (int k = 0; k < n; ++k) {
    const unsigned flags = ch.read(k, VectorXd::Constant(3, k), VectorXd::Zero(3), q, qd);
    if (flags & kFaultDropped) {
      ++dropped;
      EXPECT_EQ(q[1], previous);  // the last reading, held
    } else {
      EXPECT_EQ(q[1], k);
    }
    previous = q[1];
  }
  // binomial: σ = sqrt(n p (1 − p)) ≈ 145; 5σ
  EXPECT_NEAR(dropped, 0.3 * n, 5 * std::sqrt(n * 0.3 * 0.7));
}

TEST(SensorChannel, NoiseHasTheSigmaOfItsJointClass) {
  const FaultSpec f = parse("faults: {noise: {position: {torso: 0, arm: 1.0e-3, wrist: 2.0e-3}, velocity: 0.01}}");
  SensorChannel ch(f, kJoints, 3, 1e-3);
  VectorXd q(3), qd(3);
  const int n = 40000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero(), sq_d = Eigen::Vector3d::Zero();
  const VectorXd truth = VectorXd::Constant(3, 0.5);
  for (int k = 0; k < n; ++k) {
    ch.read(k, truth, VectorXd::Zero(3), q, qd);
    const Eigen::Vector3d e = q - truth;
    sum += e;
    sq += e.cwiseAbs2();
    sq_d += qd.cwiseAbs2();
  }
  EXPECT_EQ(sq[0], 0.0);  // torso: no noise at all
  // the sample σ of n Gaussian draws has a relative spread 1/sqrt(2n) ≈ 0.35 %: 2 % is > 5 spreads
  EXPECT_NEAR(std::sqrt(sq[1] / n), 1.0e-3, 2e-5);
  EXPECT_NEAR(std::sqrt(sq[2] / n), 2.0e-3, 4e-5);
  EXPECT_NEAR(sum[1] / n, 0.0, 5 * 1.0e-3 / std::sqrt(n));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::sqrt(sq_d[i] / n), 0.01, 2e-4);  // a scalar: every class
}

TEST(SensorChannel, SameSeedSameReadingsOtherSeedOthers) {
  const FaultSpec f = parse("faults: {noise: {position: 1.0e-4}, drop_rate: 0.1}");
  SensorChannel a(f, kJoints, 11, 1e-3), b(f, kJoints, 11, 1e-3), c(f, kJoints, 12, 1e-3);
  VectorXd qa(3), qb(3), qc(3), qd(3);
  bool differ = false;
  for (int k = 0; k < 1000; ++k) {
    const VectorXd truth = VectorXd::Constant(3, 1e-3 * k);
    a.read(k, truth, truth, qa, qd);
    b.read(k, truth, truth, qb, qd);
    c.read(k, truth, truth, qc, qd);
    ASSERT_EQ(qa, qb);
    differ = differ || qa != qc;
  }
  EXPECT_TRUE(differ);
}

TEST(SensorChannel, NonFiniteBurstCoversExactlyItsCycles) {
  const FaultSpec f = parse("faults: {nonfinite: [{start: 0.005, cycles: 3}, {start: 0.02, cycles: 1, value: -inf}]}");
  SensorChannel ch(f, kJoints, 1, 1e-3);
  VectorXd q(3), qd(3);
  for (int k = 0; k < 30; ++k) {
    const unsigned flags = ch.read(k, VectorXd::Ones(3), VectorXd::Ones(3), q, qd);
    const bool expect_bad = (k >= 5 && k < 8) || k == 20;
    EXPECT_EQ((flags & kFaultNonFinite) != 0, expect_bad) << "cycle " << k;
    if (k == 6) {
      EXPECT_TRUE(std::isnan(q[0]));
    }
    if (k == 20) {
      EXPECT_EQ(qd[1], -std::numeric_limits<double>::infinity());
    }
    if (!expect_bad) {
      EXPECT_TRUE(q.allFinite());
    }
  }
}

TEST(ActuatorFaults, TheWeakJointGetsItsScaledCurveTheOthersTheirOwn) {
  const FaultSpec f = parse("faults: {weak_actuator: {joints: [r_shoulder_pitch], scale: 0.25}}");
  const VectorXd tau_max = (VectorXd(3) << 150, 100, 20).finished(), qd_max = (VectorXd(3) << 2, 3, 4).finished();
  ActuatorFaults a(f, kJoints, tau_max, qd_max, 0.5);
  const VectorXd qd = (VectorXd(3) << 0.0, 2.25, 0.0).finished();  // the shoulder halfway down its ramp
  VectorXd tau = VectorXd::Constant(3, 1e4);
  EXPECT_TRUE(a.apply(qd, tau));
  const TorqueSpeedCurve weak{0.25 * 100, 3, 0.5};
  EXPECT_DOUBLE_EQ(tau[1], weak.tau_high(2.25));  // 25 × (3 − 2.25) / 1.5 = 12.5
  EXPECT_DOUBLE_EQ(tau[1], 12.5);
  EXPECT_DOUBLE_EQ(tau[0], 150);
  EXPECT_DOUBLE_EQ(tau[2], 20);
  VectorXd small = VectorXd::Constant(3, 1.0);
  EXPECT_FALSE(a.apply(qd, small));
  FaultSpec none;
  ActuatorFaults healthy(none, kJoints, tau_max, qd_max, 0.5);
  VectorXd big = VectorXd::Constant(3, 1e4);
  EXPECT_FALSE(healthy.apply(qd, big));  // no weak actuator: nothing is touched
  EXPECT_EQ(big[0], 1e4);
}

TEST(PushFaults, TheForceActsAtTheHandFrameAsMuJoCoAppliesIt) {
  sim::Plant plant = sim::Plant::load(DUET_SOURCE_DIR "/models/duet_scene.xml");
  const FaultSpec f = parse("faults: {push: {hand: left, force: [3, -20, 5], start: 1, duration: 0.2}}");
  PushFaults pushes(f, plant);
  const mjModel& m = plant.model();
  mjData& d = plant.mutable_data();
  EXPECT_FALSE(pushes.apply(plant, 0.5));
  EXPECT_TRUE(pushes.apply(plant, 1.1));
  plant.forward();
  // MuJoCo's generalized force of xfrc_applied, against mj_applyFT of the same force at the site
  std::vector<mjtNum> ours(static_cast<std::size_t>(m.nv), 0.0), reference(static_cast<std::size_t>(m.nv), 0.0);
  const int site = plant.site_id(sim::Hand::left), body = m.site_bodyid[site];
  mjtNum force[3] = {3, -20, 5}, zero[3] = {0, 0, 0};
  mj_applyFT(&m, &d, d.xfrc_applied + 6 * body, d.xfrc_applied + 6 * body + 3, d.xipos + 3 * body, body, ours.data());
  mj_applyFT(&m, &d, force, zero, d.site_xpos + 3 * site, body, reference.data());
  double worst = 0.0, scale = 0.0;
  for (int i = 0; i < m.nv; ++i) {
    worst = std::max(worst, std::abs(ours[static_cast<std::size_t>(i)] - reference[static_cast<std::size_t>(i)]));
    scale = std::max(scale, std::abs(reference[static_cast<std::size_t>(i)]));
  }
  EXPECT_GT(scale, 1.0);
  EXPECT_LT(worst, 1e-12 * scale);
  const int right_body = m.site_bodyid[plant.site_id(sim::Hand::right)];
  for (int i = 0; i < 6; ++i) EXPECT_EQ(d.xfrc_applied[6 * right_body + i], 0.0);
  EXPECT_FALSE(pushes.apply(plant, 1.2));  // over: cleared
  for (int i = 0; i < 6; ++i) EXPECT_EQ(d.xfrc_applied[6 * body + i], 0.0);
}

TEST(PushMonitor, ExcursionAndRecoveryFromTheErrorSeries) {
  const FaultSpec f = parse("faults: {push: {hand: right, force: [0, 20, 0], start: 1, duration: 0.2}}");
  PushMonitor mon(f);
  // error: 0.2 mm before, rising to 6 mm at t = 1.2, decaying by e^(−(t − 1.2)/0.05) after
  const auto error = [](double t) {
    if (t < 1.0) return 2e-4;
    if (t < 1.2) return 2e-4 + (t - 1.0) / 0.2 * 5.8e-3;
    return 2e-4 + 5.8e-3 * std::exp(-(t - 1.2) / 0.05);
  };
  for (int k = 1; k <= 3000; ++k) {
    const double t = 1e-3 * k;
    mon.sample(t, error(t), 0.05);  // the left hand's error is not this push's
  }
  const PushMonitor::Figures& fig = mon.figures().at(0);
  EXPECT_DOUBLE_EQ(fig.baseline, 2e-4);
  EXPECT_NEAR(fig.excursion, 6e-3, 1e-9);
  EXPECT_NEAR(fig.excursion_time, 1.2, 1e-9);
  ASSERT_TRUE(fig.recovery_time.has_value());
  // back under baseline + 1 mm when 5.8e-3 e^(−τ/0.05) ≤ 1e-3: τ = 0.05 ln 5.8 = 87.9 ms
  EXPECT_NEAR(*fig.recovery_time, 0.05 * std::log(5.8), 1.5e-3);
}

TEST(ReadFaults, BadValuesNameTheFileLineAndKey) {
  EXPECT_NE(parse_error("faults: {latency: -1}").find("faults.yaml:1"), std::string::npos);
  EXPECT_NE(parse_error("faults: {latency: -1}").find("faults.latency"), std::string::npos);
  EXPECT_NE(parse_error("faults: {lag: 2}").find("lag"), std::string::npos);
  EXPECT_NE(parse_error("faults: {drop_rate: 1.5}").find("faults.drop_rate"), std::string::npos);
  EXPECT_NE(parse_error("faults:\n  weak_actuator: {joints: [r_knee], scale: 0.5}").find("'r_knee' is not a joint"),
            std::string::npos);
  EXPECT_NE(parse_error("faults:\n  push: {hand: right, force: [0, 20, 0], start: 12}").find("starts after the run's end"),
            std::string::npos);
  EXPECT_NE(parse_error("faults:\n  push: {hand: middle, force: [0, 20, 0]}").find("faults.push.hand"), std::string::npos);
  EXPECT_NE(parse_error("faults:\n  push: {hand: right}").find("missing key 'force'"), std::string::npos);
  EXPECT_NE(parse_error("faults:\n  nonfinite: [{start: 1, value: zero}]").find("faults.nonfinite.0.value"),
            std::string::npos);
  EXPECT_NE(parse_error("faults: {skip: 3}").find("expected a map or a list of maps"), std::string::npos);
  EXPECT_NE(parse_error("faults: {noise: {position: .nan}}").find("faults.noise.position"), std::string::npos);
}

TEST(ReadFaults, TheResolvedMapReadsBackTheSame) {
  const FaultSpec f = parse(
      "faults:\n  noise: {position: {arm: 1.0e-4}, velocity: 2.0e-3}\n  latency: 2\n  drop_rate: 0.01\n"
      "  nonfinite: {start: 3, cycles: 4, value: inf}\n  weak_actuator: {joints: all, scale: 0.5}\n"
      "  push: [{hand: left, force: [1, 2, 3], start: 4, duration: 0.5}]\n  skip: {start: 5, cycles: 2}\n");
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "faults" << YAML::Value;
  f.emit(out);
  out << YAML::EndMap;
  const FaultSpec g = parse(out.c_str());
  EXPECT_EQ(g.noise_position.arm, 1.0e-4);
  EXPECT_EQ(g.noise_position.torso, 0.0);
  EXPECT_EQ(g.noise_velocity.wrist, 2.0e-3);
  EXPECT_EQ(g.latency, 2);
  EXPECT_EQ(g.drop_rate, 0.01);
  ASSERT_EQ(g.nonfinite.size(), 1u);
  EXPECT_EQ(g.nonfinite[0].cycles, 4);
  EXPECT_EQ(g.nonfinite[0].value, std::numeric_limits<double>::infinity());
  ASSERT_EQ(g.weak.size(), 1u);
  EXPECT_TRUE(g.weak[0].joints.empty());
  ASSERT_EQ(g.pushes.size(), 1u);
  EXPECT_EQ(g.pushes[0].hand, sim::Hand::left);
  EXPECT_EQ(g.pushes[0].force, Vector3d(1, 2, 3));
  ASSERT_EQ(g.skips.size(), 1u);
  EXPECT_EQ(g.skips[0].cycles, 2);
}

TEST(ReadFaults, ModelErrorReadsBackAndRefusesBadValues) {
  const FaultSpec f = parse(
      "faults:\n  model_error: {mass_scale: 1.1, payload: {right: 0.5}, friction_scale: 2, damping_scale: 0.5}\n");
  EXPECT_TRUE(f.any());
  EXPECT_EQ(f.model_error.mass_torso, 1.1);
  EXPECT_EQ(f.model_error.mass_wrist, 1.1);
  EXPECT_EQ(f.model_error.payload_right, 0.5);
  EXPECT_EQ(f.model_error.payload_left, 0.0);
  EXPECT_EQ(f.model_error.friction_scale, 2.0);
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "faults" << YAML::Value;
  f.emit(out);
  out << YAML::EndMap;
  const FaultSpec g = parse(out.c_str());
  EXPECT_EQ(g.model_error.mass_arm, 1.1);
  EXPECT_EQ(g.model_error.payload_right, 0.5);
  EXPECT_EQ(g.model_error.damping_scale, 0.5);
  EXPECT_FALSE(parse("faults: {latency: 1}").model_error.any());
  EXPECT_NE(parse_error("faults:\n  model_error: {mass_scale: 0}").find("faults.model_error.mass_scale"),
            std::string::npos);
  EXPECT_NE(parse_error("faults:\n  model_error: {mass_scale: {torso: -1}}").find("faults.model_error.mass_scale.torso"),
            std::string::npos);
  EXPECT_NE(parse_error("faults:\n  model_error: {payload: {middle: 1}}").find("middle"), std::string::npos);
  EXPECT_NE(parse_error("faults:\n  model_error: {inertia: 2}").find("inertia"), std::string::npos);
}

// MuJoCo's own subtree masses (mj_setConst, from its body masses) against the scaling asked for
TEST(ModelError, ThePlantCarriesTheScaledMassesAndThePayloads) {
  const std::string scene = DUET_SOURCE_DIR "/models/duet_scene.xml";
  sim::Plant nominal = sim::Plant::load(scene);
  const sim::JointSet qp = nominal.joints(qp_joint_names());
  const mjModel& m0 = nominal.model();
  const auto body_of = [&](const char* joint) { return m0.jnt_bodyid[mj_name2id(&m0, mjOBJ_JOINT, joint)]; };
  const int base = body_of("torso_yaw") > 0 ? m0.body_parentid[body_of("torso_yaw")] : 0;
  const int torso = body_of("torso_yaw"), shoulder = body_of("r_shoulder_yaw"), wrist = body_of("r_wrist_pitch");
  const auto subtree = [](const sim::Plant& p, int b) { return p.model().body_subtreemass[b]; };

  {  // every class 1.1 and 0.5 kg in each hand: the robot gains 10 % of all that hangs on the torso, plus 1 kg
    sim::Plant plant = sim::Plant::load(scene);
    const std::vector<double> qpos(plant.data().qpos, plant.data().qpos + plant.model().nq);
    ModelError e;
    e.mass_torso = e.mass_arm = e.mass_wrist = 1.1;
    e.payload_right = e.payload_left = 0.5;
    apply_model_error(e, qp, plant);
    EXPECT_NEAR(subtree(plant, base), subtree(nominal, base) + 0.1 * subtree(nominal, torso) + 1.0, 1e-9);
    EXPECT_NEAR(subtree(plant, wrist), 1.1 * subtree(nominal, wrist) + 0.5, 1e-9);
    for (int i = 0; i < plant.model().nq; ++i) EXPECT_EQ(plant.data().qpos[i], qpos[static_cast<std::size_t>(i)]);
  }
  {  // the arm class alone doubled: the right arm's subtree gains what lies between shoulder and wrist
    sim::Plant plant = sim::Plant::load(scene);
    ModelError e;
    e.mass_arm = 2.0;
    apply_model_error(e, qp, plant);
    EXPECT_NEAR(subtree(plant, wrist), subtree(nominal, wrist), 1e-12);
    EXPECT_NEAR(subtree(plant, shoulder), 2.0 * subtree(nominal, shoulder) - subtree(nominal, wrist), 1e-9);
    EXPECT_NEAR(plant.model().body_inertia[3 * shoulder + 1], 2.0 * m0.body_inertia[3 * shoulder + 1], 1e-15);
  }
  {  // friction and damping of the QP joints, not of the held ones
    sim::Plant plant = sim::Plant::load(scene);
    ModelError e;
    e.friction_scale = 3.0;
    e.damping_scale = 0.5;
    apply_model_error(e, qp, plant);
    const int elbow = m0.jnt_dofadr[mj_name2id(&m0, mjOBJ_JOINT, "r_elbow_pitch")];
    const int finger = m0.jnt_dofadr[mj_name2id(&m0, mjOBJ_JOINT, "r_index_mcp")];
    ASSERT_GT(m0.dof_frictionloss[elbow], 0.0);
    EXPECT_EQ(plant.model().dof_frictionloss[elbow], 3.0 * m0.dof_frictionloss[elbow]);
    EXPECT_EQ(plant.model().dof_damping[elbow], 0.5 * m0.dof_damping[elbow]);
    EXPECT_EQ(plant.model().dof_damping[finger], m0.dof_damping[finger]);
    EXPECT_EQ(subtree(plant, base), subtree(nominal, base));
  }
}

}  // namespace
}  // namespace duet::app
