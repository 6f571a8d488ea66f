#pragma once
// A scenario file (YAML), read strictly: every key, its type and range are checked, defaults are
// those of docs/scenarios.md, and `--set KEY=VALUE` overrides are applied before the checks.
// The Scenario struct is the resolved file: resolved_yaml() writes it for the run's folder.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "duet/ik/bimanual_ik.hpp"
#include "duet/sim/scene_data.hpp"
#include "duet/types.hpp"
#include "fault_spec.hpp"
#include "yaml_reader.hpp"

namespace duet::app {

// Where a generator's poses are anchored.
struct PoseRef {
  enum class Kind {
    Home,             // the hand's pose at the home posture
    PhaseStart,       // the desired pose at the start of the phase (continuity)
    TrajectoryStart,  // the pose of the scenario's `trajectory` at its t = 0
  };
  Kind kind = Kind::PhaseStart;
  Vector3d offset = Vector3d::Zero();       // m, added in W
  Vector3d rotate = Vector3d::Zero();       // rad, a W-frame rotation vector applied on the left
};

struct GeneratorSpec {
  enum class Type { Hold, Sine, MinJerk, Replay, Trajectory /* the scenario's `trajectory` */ };
  Type type = Type::Hold;
  PoseRef at;        // hold: the pose; sine: the centre; min_jerk: the end (`to`)
  // sine (Table I)
  Vector3d position_amplitude = Vector3d::Zero();
  Vector3d orientation_amplitude = Vector3d::Zero();  // rad
  double frequency = 0.0;
  Vector3d phase = Vector3d::Zero();
  // min_jerk
  double duration = 0.0;  // s; 0: the phase's duration
  // replay
  std::string file;
  double filter_time_constant = 0.05;
  Vector3d scale = Vector3d::Ones();  // applied to the recorded positions
};

struct PhaseSpec {
  std::string name;
  double duration = 0.0;  // s; the last phase runs to the end (0 there)
  double start = 0.0;     // s, resolved
  GeneratorSpec primary;
  std::optional<GeneratorSpec> secondary;  // used while bimanual is off
  std::optional<bool> bimanual;
  std::optional<ik::Mode> mode;
  std::optional<Vector6d> spring_force;
  bool capture_relative_target = false;  // T := current reference relative pose at phase start
  std::optional<bool> grasp;             // E2: grasp (true) or release (false) the object at phase start
  bool measure = false;                  // E2: the object's force statistics are taken over this phase
};

struct Expectation {
  std::string text;      // as written
  std::string metric;    // a dotted path into summary.json
  std::string op;        // <, <=, >, >=, ==, !=
  std::string rhs_name;  // a dotted summary path on the right, or empty
  std::vector<double> rhs_values;  // numbers on the right (added to rhs_name's value when both)
  std::string where;     // file:line:column
};

// The IK settings a scenario starts from: core's defaults, except the T-N headroom and the joint-limit
// margin. A scenario runs
// the plant under the torque stabilizer, whose feedback needs the torque the QP leaves it
// (docs/controller.md, "Torque headroom"): 0.15. Core's 0 is the paper's curve, which the IK's own
// tests and `duet bench cycle` measure.
inline ik::IKSettings scenario_ik_defaults() {
  ik::IKSettings s;
  s.tn_headroom = 0.15;
  s.joint_limit_margin = 0.002;  // rad: the plant's tracking error at the limits (docs/fidelity.md)
  return s;
}

// The keys of the flat sections (name, seed, duration, model, control, ik, stabilizer, log) are the
// rows of app/schema/settings_table.cpp, which names the member each sets.
struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  double duration = 10.0;  // s

  // models
  std::string mjcf = "models/duet_scene.xml";
  std::string urdf = "models/duet.urdf";
  std::string home = "models/home_pose.yaml";
  std::string self_collision_model = "models/self_collision.yaml";
  // log and summarise the self-collision distances (reference and plant) and the plant's
  // self-contacts; also whenever ik.self_collision.enabled (docs/self_collision.md)
  bool report_self_collision = false;
  // the MJCF's self-contact pairs checked by the plant; off by default: E1's Table I sine drives the
  // left arm through the chest (docs/self_collision.md), and the shipped runs stay as they were
  bool plant_self_contacts = false;
  bool self_collision_monitored() const { return report_self_collision || ik.self_collision.enabled; }

  // the controller (SPEC §2; Table II defaults): control.dt is ik.dt, the controller period
  ik::IKSettings ik = scenario_ik_defaults();
  int substeps = 1;                // plant steps per control cycle (plant timestep = ik.dt / substeps)
  double stabilizer_omega = 30.0;  // rad/s: Kp = ω², Kd = 2ω
  double stabilizer_omega_torso = 60.0;  // rad/s, the torso joints' (docs/controller.md, "Stabilizer")
  bool stabilizer_friction_compensation = true;  // + D q̇_ref + F tanh(q̇_ref / v_f)
  // m/s, rad/s: the band's rows keep tracking_margin / stabilizer_omega inside it besides
  // ik.band_margin, the stabilizer's lag behind its reference planned in (docs/fidelity.md, "The
  // tracking margin": the plant's largest |d_plant − d_ref| on the 0.1 Hz / 25° sine is ≈ 0.15 rad/s / ω)
  Vector6d tracking_margin = Vector6d::Zero();
  // the band's and the joint limits' damper ω_n at most min(stabilizer_omega, stabilizer_omega_torso)
  // / this (∞: no bound); a reference that brakes faster than the stabilizer follows takes the plant
  // past the band's edge (docs/fidelity.md, "The dampers and the stabilizer")
  double damper_stabilizer_ratio = 3.0;
  // the IK's settings as the run uses them: ik with the tracking margin added to band_margin and the
  // dampers' ω_n bounded by the stabilizer's
  ik::IKSettings ik_settings() const;

  GeneratorSpec trajectory;
  std::vector<PhaseSpec> phases;
  sim::ObjectParams object;  // E2; type "none" by default
  FaultSpec faults;          // docs/faults.md; none by default

  // log
  int log_every = 1;
  bool log_joint_speeds = false;  // qd_<joint> columns: the plant's QP joint speeds
  bool log_joint_positions = false;  // qref_<joint>, q_<joint> columns: the reference's and the plant's

  std::vector<Expectation> expect;

  // the YAML of the resolved scenario (every key, defaults filled in)
  std::string resolved_yaml() const;
};

// Reads and checks `path` with the overrides applied; `figures` are the summary.json names an
// expect: line may use (the run's reports know them: load_scenario in app/report/expect.hpp passes
// summary_metrics()). Throws InputError (file:line:column, key).
Scenario read_scenario(const std::string& path, const std::vector<std::string>& overrides,
                       const std::vector<std::string>& figures);

}  // namespace duet::app
