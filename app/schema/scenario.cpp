#include "scenario.hpp"

#include "object_spec.hpp"
#include "duet/ik/balance.hpp"
#include "duet/pose_generator.hpp"
#include "paths.hpp"
#include "home_pose.hpp"
#include "settings_table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace duet::app {
namespace {

constexpr double kDeg = M_PI / 180.0;

PoseRef read_pose_ref(const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* key,
                      PoseRef::Kind fallback) {
  PoseRef ref;
  ref.kind = fallback;
  const YAML::Node n = parent[key];
  if (!n) return ref;
  const std::string full = YamlReader::join(path, key);
  const auto kind_of = [&](const YAML::Node& node, const std::string& p, const std::string& s) {
    if (s == "home") return PoseRef::Kind::Home;
    if (s == "phase_start") return PoseRef::Kind::PhaseStart;
    if (s == "trajectory_start") return PoseRef::Kind::TrajectoryStart;
    r.fail(node, p, "'" + s + "' is not one of: home | phase_start | trajectory_start");
  };
  if (n.IsScalar()) {
    ref.kind = kind_of(n, full, n.Scalar());
    return ref;
  }
  r.check_map(n, full, {"from", "offset", "rotate_deg"});
  ref.kind = kind_of(n["from"], YamlReader::join(full, "from"), r.string(n, full, "from", "phase_start"));
  ref.offset = r.vector<3>(n, full, "offset", Vector3d::Zero(), -5.0, 5.0);
  ref.rotate = r.vector<3>(n, full, "rotate_deg", Vector3d::Zero(), -180.0, 180.0) * kDeg;
  return ref;
}

GeneratorSpec read_generator(const YamlReader& r, const YAML::Node& n, const std::string& path, bool allow_trajectory,
                             const std::filesystem::path& base_dir) {
  GeneratorSpec g;
  if (n.IsScalar()) {
    if (allow_trajectory && n.Scalar() == "trajectory") {
      g.type = GeneratorSpec::Type::Trajectory;
      return g;
    }
    if (n.Scalar() == "hold") return g;
    r.fail(n, path, std::string("expected a generator map {type: ...}") + (allow_trajectory ? ", 'trajectory'" : "") +
                        " or 'hold'");
  }
  if (!n.IsMap()) r.fail(n, path, "expected a generator map {type: hold | sine | min_jerk | replay}");
  const std::string type = r.choice(n, path, "type", "", {"hold", "sine", "min_jerk", "replay"});
  if (type == "hold") {
    r.check_map(n, path, {"type", "at"});
    g.type = GeneratorSpec::Type::Hold;
    g.at = read_pose_ref(r, n, path, "at", PoseRef::Kind::PhaseStart);
  } else if (type == "sine") {
    r.check_map(n, path, {"type", "center", "position_amplitude", "orientation_amplitude_deg", "frequency", "phase"});
    g.type = GeneratorSpec::Type::Sine;
    g.at = read_pose_ref(r, n, path, "center", PoseRef::Kind::Home);
    g.position_amplitude = r.vector<3>(n, path, "position_amplitude", Vector3d::Zero(), 0.0, 2.0);
    g.orientation_amplitude = r.vector<3>(n, path, "orientation_amplitude_deg", Vector3d::Zero(), 0.0, 90.0) * kDeg;
    g.frequency = r.number(n, path, "frequency", 0.0, 0.0, 10.0);
    g.phase = r.vector<3>(n, path, "phase", Vector3d::Zero(), -2 * M_PI, 2 * M_PI);
  } else if (type == "min_jerk") {
    r.check_map(n, path, {"type", "to", "duration"});
    g.type = GeneratorSpec::Type::MinJerk;
    if (!n["to"]) r.fail(n, path, "min_jerk needs 'to' (home | phase_start | trajectory_start | {from, offset, rotate_deg})");
    g.at = read_pose_ref(r, n, path, "to", PoseRef::Kind::PhaseStart);
    g.duration = r.number(n, path, "duration", 0.0, 0.0, 1e6);
  } else {
    r.check_map(n, path, {"type", "file", "filter_time_constant", "scale", "at"});
    g.type = GeneratorSpec::Type::Replay;
    g.file = r.string(n, path, "file", "");
    if (g.file.empty()) r.fail(n, path, "replay needs 'file' (a CSV: t, px, py, pz, qw, qx, qy, qz)");
    std::filesystem::path f(g.file);
    if (f.is_relative()) f = base_dir / f;
    if (!std::filesystem::exists(f)) r.fail(n["file"], YamlReader::join(path, "file"), "no such file: " + f.string());
    g.file = f.string();
    read_wrist_csv(g.file);  // a bad CSV is bad input: refused here, before any results folder exists
    g.filter_time_constant = r.number(n, path, "filter_time_constant", 0.05, 0.0, 10.0);
    g.scale = r.vector<3>(n, path, "scale", Vector3d::Ones(), -10.0, 10.0);
    g.at = read_pose_ref(r, n, path, "at", PoseRef::Kind::Home);
  }
  return g;
}

Expectation read_expectation(const YamlReader& r, const YAML::Node& n, const std::string& path,
                             const std::vector<std::string>& known) {
  if (!n.IsScalar()) r.fail(n, path, "expected a string 'METRIC OP VALUE', e.g. 'samples_outside_band.reference == 0'");
  Expectation e;
  e.text = r.text(n, path);
  e.where = r.where(n, path);
  static const char* kOps[] = {"<=", ">=", "==", "!=", "<", ">"};
  std::size_t at = std::string::npos;
  for (const char* op : kOps) {
    const std::size_t p = e.text.find(op);
    if (p != std::string::npos && p < at) {
      at = p;
      e.op = op;
    }
  }
  if (at == std::string::npos) r.fail(n, path, "no comparison (<, <=, >, >=, ==, !=) in '" + e.text + "'");
  const auto trim = [](std::string s) {
    const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  };
  e.metric = trim(e.text.substr(0, at));
  std::string rhs = trim(e.text.substr(at + e.op.size()));
  if (e.metric.empty() || rhs.empty()) r.fail(n, path, "expected 'METRIC OP VALUE' in '" + e.text + "'");
  // VALUE: a number, a [list], a summary name, or NAME + number/list, NAME * number
  const auto parse_values = [&](const std::string& text) {
    std::vector<double> out;
    YAML::Node v;
    try {
      v = YAML::Load(text);
    } catch (const YAML::Exception&) {
      r.fail(n, path, "'" + text + "' is not a number or a list of numbers");
    }
    const auto num = [&](const YAML::Node& s) {
      double x = 0;
      try {
        x = s.as<double>();
      } catch (const YAML::Exception&) {
        r.fail(n, path, "'" + text + "' is not a number or a list of numbers");
      }
      if (!std::isfinite(x)) r.fail(n, path, "'" + text + "' is not finite");
      return x;
    };
    if (v.IsScalar()) out.push_back(num(v));
    else if (v.IsSequence())
      for (const auto& x : v) out.push_back(num(x));
    else r.fail(n, path, "'" + text + "' is not a number or a list of numbers");
    return out;
  };
  const bool starts_numeric = rhs[0] == '[' || rhs[0] == '-' || rhs[0] == '.' || std::isdigit(static_cast<unsigned char>(rhs[0]));
  if (starts_numeric) {
    e.rhs_values = parse_values(rhs);
  } else {
    const std::size_t plus = rhs.find('+');
    e.rhs_name = trim(rhs.substr(0, plus));
    if (plus != std::string::npos) e.rhs_values = parse_values(trim(rhs.substr(plus + 1)));
  }
  // both names must be figures of summary.json: a typo would otherwise only show after the run
  for (const std::string* name : {&e.metric, &e.rhs_name}) {
    if (name->empty()) continue;
    if (std::find(known.begin(), known.end(), *name) != known.end()) continue;
    const std::string group = name->substr(0, name->find('.'));
    std::string near;
    for (const std::string& k : known)
      if (k.substr(0, k.find('.')) == group) near += (near.empty() ? "" : ", ") + k;
    r.fail(n, path, "no figure '" + *name + "' in summary.json" + (near.empty() ? " (docs/scenarios.md lists them)" : "; under '" + group + "': " + near));
  }
  return e;
}

// seconds in a message: as short as the value allows (3, 0.25, 2.0000001), to `digits` digits
std::string seconds(double t, int digits = 10) {
  std::ostringstream s;
  s.precision(digits);
  s << t;
  return s.str();
}

// the node of a dotted key ("ik.damper.omega_n") where the file (or a --set) gives it, else null
YAML::Node node_of(const YamlReader& r, const std::string& key) {
  YAML::Node n;
  n.reset(r.root());  // (reset rebinds; operator= would write into the tree)
  std::size_t from = 0;
  for (std::size_t dot; n && n.IsMap(); from = dot + 1) {
    dot = key.find('.', from);
    const YAML::Node child = n[key.substr(from, dot - from)];
    n.reset(child);
    if (dot == std::string::npos) return n;
  }
  return YAML::Node();
}

// the band's rows keep band_margin + tracking_margin / ω inside the band on each side: less than half
// the tolerance, per axis, or no motion is left inside it
void check_band_margins(const YamlReader& r, const Scenario& s) {
  const char* axes[6] = {"x", "y", "z", "rx", "ry", "rz"};
  const YAML::Node tracking = node_of(r, "ik.tracking_margin"), band = node_of(r, "ik.band_margin");
  const YAML::Node node = tracking ? tracking : band ? band : r.root();
  if (s.stabilizer_omega <= 0.0 && (s.tracking_margin.array() > 0.0).any())
    r.fail(node, "ik.tracking_margin", "needs stabilizer.omega > 0 (the margin is tracking_margin / stabilizer.omega)");
  const Vector6d m = s.ik_settings().band_margin;
  for (int i = 0; i < 6; ++i) {
    if (2.0 * m[i] < s.ik.delta_d[i]) continue;
    const double scale = i < 3 ? 1.0 : 180.0 / M_PI;
    std::ostringstream what;
    what << "on " << axes[i] << " the band's rows would keep " << m[i] * scale << (i < 3 ? " m" : " deg")
         << " inside a tolerance of " << s.ik.delta_d[i] * scale << (i < 3 ? " m" : " deg")
         << " (ik.band_margin + ik.tracking_margin / stabilizer.omega must be under half the tolerance): "
            "lower ik.tracking_margin, raise stabilizer.omega or widen ik.tolerance";
    r.fail(node, tracking ? "ik.tracking_margin" : "ik.band_margin", what.str());
  }
}

// the products of a rate and the controller period that the IK needs below 1 (the paper: ω_n at
// most a tenth of the sampling rate), and an objective that stays positive definite; named by the
// key the file gives, else by control.dt
void check_ik_rates(const YamlReader& r, const Scenario& s) {
  const double dt = s.ik.dt;
  const struct {
    const char* key;
    double rate;
    bool ok;
  } rates[] = {
      {"ik.damper.omega_n", s.ik.omega_n, s.ik.omega_n * dt < 1.0},
      {"ik.joint_limits.omega_n", s.ik.joint_omega_n, s.ik.joint_omega_n * dt < 1.0},
      {"ik.self_collision.omega_n", s.ik.self_collision.omega_n, s.ik.self_collision.omega_n * dt < 1.0},
      {"ik.velocity_box.gain", s.ik.velocity_box_gain, s.ik.velocity_box_gain * dt <= 1.0},
  };
  for (const auto& x : rates) {
    if (x.ok) continue;
    const YAML::Node at = node_of(r, x.key);
    std::ostringstream what;
    what << x.rate << " 1/s at control.dt = " << dt << " s: " << x.key << " times control.dt must be "
         << (std::string(x.key) == "ik.velocity_box.gain" ? "<= 1" : "< 1 (the paper: at most a tenth of the sampling rate)");
    if (at) r.fail(at, x.key, what.str());
    const YAML::Node dt_node = node_of(r, "control.dt");
    r.fail(dt_node ? dt_node : r.root(), "control.dt", what.str());
  }
  if (!(s.ik.W2 + s.ik.W3 > 0.0)) {
    const YAML::Node at = node_of(r, "ik.weights.smoothing");
    r.fail(at ? at : r.root(), "ik.weights.smoothing",
           "ik.weights.smoothing and ik.weights.posture are both 0: the QP's Hessian needs one of them > 0");
  }
}

constexpr double kShortestPhase = 1e-3;  // s, the least `duration` of a phase

// A phase that is not the last ends at `end`: before the scenario's duration by at least the
// shortest phase, which the last one then lasts at least (so the resolved scenario, which writes
// the last phase's duration, reads back). Times within kTimeTol of each other are the same time:
// sums of durations carry rounding (0.1 + 0.2 is 0.30000000000000004).
constexpr double kTimeTol = 1e-9;  // s

void check_phase_end(const YamlReader& r, const YAML::Node& phase, const std::string& path, double end,
                     double duration, const YAML::Node& last, std::size_t last_index) {
  const auto fail = [&](const std::string& what) {
    r.fail(phase["duration"], path + ".duration", "phases end at " + seconds(end) + " s, " + what);
  };
  if (end > duration + kTimeTol) fail("past the scenario's duration " + seconds(duration) + " s");
  const std::string name = last.IsMap() && last["name"] && last["name"].IsScalar() ? last["name"].Scalar()
                                                                                   : "phase" + std::to_string(last_index);
  if (end >= duration - kTimeTol) fail("the scenario's duration: the last phase ('" + name + "') would get no time");
  if (duration - end < kShortestPhase - kTimeTol)
    fail("leaving the last phase ('" + name + "') " + seconds(duration - end, 3) + " s of the scenario's " +
         seconds(duration) + " s, less than the shortest phase (" + seconds(kShortestPhase) + " s)");
}

void emit_vec(YAML::Emitter& out, const Eigen::Ref<const VectorXd>& v, double scale = 1.0) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << v[i] * scale;
  out << YAML::EndSeq;
}

void emit_pose_ref(YAML::Emitter& out, const PoseRef& p) {
  const char* kind = p.kind == PoseRef::Kind::Home ? "home"
                     : p.kind == PoseRef::Kind::PhaseStart ? "phase_start" : "trajectory_start";
  out << YAML::BeginMap << YAML::Key << "from" << YAML::Value << kind;
  out << YAML::Key << "offset" << YAML::Value;
  emit_vec(out, p.offset);
  out << YAML::Key << "rotate_deg" << YAML::Value;
  emit_vec(out, p.rotate, 1.0 / kDeg);
  out << YAML::EndMap;
}

void emit_generator(YAML::Emitter& out, const GeneratorSpec& g) {
  using T = GeneratorSpec::Type;
  if (g.type == T::Trajectory) {
    out << "trajectory";
    return;
  }
  out << YAML::BeginMap;
  switch (g.type) {
    case T::Hold:
      out << YAML::Key << "type" << YAML::Value << "hold" << YAML::Key << "at" << YAML::Value;
      emit_pose_ref(out, g.at);
      break;
    case T::Sine:
      out << YAML::Key << "type" << YAML::Value << "sine" << YAML::Key << "center" << YAML::Value;
      emit_pose_ref(out, g.at);
      out << YAML::Key << "position_amplitude" << YAML::Value;
      emit_vec(out, g.position_amplitude);
      out << YAML::Key << "orientation_amplitude_deg" << YAML::Value;
      emit_vec(out, g.orientation_amplitude, 1.0 / kDeg);
      out << YAML::Key << "frequency" << YAML::Value << g.frequency << YAML::Key << "phase" << YAML::Value;
      emit_vec(out, g.phase);
      break;
    case T::MinJerk:
      out << YAML::Key << "type" << YAML::Value << "min_jerk" << YAML::Key << "to" << YAML::Value;
      emit_pose_ref(out, g.at);
      out << YAML::Key << "duration" << YAML::Value << g.duration;
      break;
    case T::Replay:
      out << YAML::Key << "type" << YAML::Value << "replay" << YAML::Key << "file" << YAML::Value << g.file;
      out << YAML::Key << "filter_time_constant" << YAML::Value << g.filter_time_constant;
      out << YAML::Key << "scale" << YAML::Value;
      emit_vec(out, g.scale);
      out << YAML::Key << "at" << YAML::Value;
      emit_pose_ref(out, g.at);
      break;
    case T::Trajectory: break;
  }
  out << YAML::EndMap;
}

}  // namespace

Scenario read_scenario(const std::string& path, const std::vector<std::string>& overrides,
                       const std::vector<std::string>& figures) {
  YamlReader r = YamlReader::from_file(path);
  for (const std::string& o : overrides) r.apply_override(o);
  const YAML::Node& root = r.root();
  const std::filesystem::path base_dir = std::filesystem::absolute(path).parent_path();

  Scenario s;
  s.file = path;
  s.name = std::filesystem::path(path).stem().string();
  read_settings(r, {"trajectory", "phases", "object", "faults", "expect"}, s);
  if (const auto& sc = s.ik.self_collision; !(sc.influence_distance > sc.safety_distance)) {
    const YAML::Node node = node_of(r, "ik.self_collision");
    r.fail(node ? node : root, "ik.self_collision", "influence_distance must be greater than safety_distance");
  }

  check_band_margins(r, s);
  check_ik_rates(r, s);
  if (const std::string polygon = ik::support_polygon_error(s.ik.balance.support, s.ik.balance.margin); !polygon.empty()) {
    const YAML::Node support = node_of(r, "ik.balance.support"), margin = node_of(r, "ik.balance.margin");
    const YAML::Node node = support ? support : margin ? margin : root;
    r.fail(node, support || !margin ? "ik.balance.support" : "ik.balance.margin", polygon);
  }

  if (const YAML::Node t = root["trajectory"]) s.trajectory = read_generator(r, t, "trajectory", false, base_dir);

  if (const YAML::Node ph = root["phases"]) {
    if (!ph.IsSequence() || ph.size() == 0) r.fail(ph, "phases", "expected a non-empty list of phases");
    double start = 0.0;
    for (std::size_t i = 0; i < ph.size(); ++i) {
      const std::string p = "phases." + std::to_string(i);
      const YAML::Node n = ph[i];
      r.check_map(n, p, {"name", "duration", "primary", "secondary", "bimanual", "mode", "spring_force",
                         "capture_relative_target", "grasp", "measure"});
      PhaseSpec phase;
      phase.name = r.string(n, p, "name", "phase" + std::to_string(i));
      const bool last = i + 1 == ph.size();
      if (!last && !n["duration"]) r.fail(n, p, "every phase but the last needs a 'duration'");
      phase.duration = r.number(n, p, "duration", 0.0, kShortestPhase, 1e6);
      phase.start = start;
      start += phase.duration;
      if (!last) check_phase_end(r, n, p, start, s.duration, ph[ph.size() - 1], ph.size() - 1);
      phase.primary = n["primary"] ? read_generator(r, n["primary"], p + ".primary", true, base_dir) : GeneratorSpec{};
      if (n["secondary"]) phase.secondary = read_generator(r, n["secondary"], p + ".secondary", true, base_dir);
      if (n["bimanual"]) phase.bimanual = r.boolean(n, p, "bimanual", true);
      if (n["mode"]) phase.mode = read_mode(r, n, p, "mode");
      phase.spring_force = r.vector<6>(n, p, "spring_force", -1e4, 1e4);
      phase.capture_relative_target = r.boolean(n, p, "capture_relative_target", false);
      if (n["grasp"]) phase.grasp = r.boolean(n, p, "grasp", true);
      phase.measure = r.boolean(n, p, "measure", false);
      s.phases.push_back(phase);
    }
  } else {
    PhaseSpec only;
    only.name = "main";
    only.primary.type = root["trajectory"] ? GeneratorSpec::Type::Trajectory : GeneratorSpec::Type::Hold;
    s.phases.push_back(only);
  }
  for (std::size_t i = 0; i < s.phases.size(); ++i) {
    PhaseSpec& ph = s.phases[i];
    if (ph.primary.type == GeneratorSpec::Type::Trajectory && !root["trajectory"]) {
      const std::string p = "phases." + std::to_string(i) + ".primary";
      if (root["phases"] && root["phases"][i]["primary"])
        r.fail(root["phases"][i]["primary"], p, "follows 'trajectory', but the scenario defines none");
      r.fail(root, "trajectory", "phase '" + ph.name + "' follows 'trajectory', but the scenario defines none");
    }
    if (ph.primary.type == GeneratorSpec::Type::MinJerk && ph.primary.duration <= 0.0) {
      if (ph.duration <= 0.0) r.fail(root["phases"], "phases", "min_jerk in the last phase needs its own 'duration'");
      ph.primary.duration = ph.duration;
    }
    if (ph.secondary && ph.secondary->type == GeneratorSpec::Type::MinJerk && ph.secondary->duration <= 0.0) {
      if (ph.duration <= 0.0) r.fail(root["phases"], "phases", "min_jerk in the last phase needs its own 'duration'");
      ph.secondary->duration = ph.duration;
    }
  }
  s.phases.back().duration = s.duration - s.phases.back().start;

  if (const YAML::Node o = root["object"]) s.object = read_object_spec(r, o, "object");
  if (s.object.type == "none" && root["phases"]) {
    for (std::size_t i = 0; i < s.phases.size(); ++i) {
      for (const char* key : {"grasp", "measure"}) {
        const YAML::Node n = root["phases"][i][key];
        if (n && !(n.IsScalar() && n.Scalar() == "false"))
          r.fail(n, "phases." + std::to_string(i) + "." + key, "the scenario has no object (object.type is none)");
      }
    }
  }
  if (const YAML::Node f = root["faults"]) s.faults = read_faults(r, f, qp_joint_names(), s.duration);

  if (const YAML::Node e = root["expect"]) {
    if (!e.IsSequence()) r.fail(e, "expect", "expected a list of 'METRIC OP VALUE' strings");
    for (std::size_t i = 0; i < e.size(); ++i) s.expect.push_back(read_expectation(r, e[i], "expect." + std::to_string(i), figures));
  }
  return s;
}

ik::IKSettings Scenario::ik_settings() const {
  ik::IKSettings settings = ik;
  if (stabilizer_omega > 0.0) settings.band_margin += tracking_margin / stabilizer_omega;
  // the dampers' ω_n at most the slowest stabilizer loop's ω / ratio (an outer loop slower than its
  // inner one): ω_n = 20 against ω = 30 takes the plant 0.29° past a 0.5° band, 0.21° at ω_n = 10
  double slowest = std::numeric_limits<double>::infinity();  // of the loops that feed back (ω > 0)
  for (const double w : {stabilizer_omega, stabilizer_omega_torso})
    if (w > 0.0) slowest = std::min(slowest, w);
  if (std::isfinite(slowest) && std::isfinite(damper_stabilizer_ratio)) {
    const double omega_n_max = slowest / damper_stabilizer_ratio;
    settings.omega_n = std::min(settings.omega_n, omega_n_max);
    settings.joint_omega_n = std::min(settings.joint_omega_n, omega_n_max);
  }
  return settings;
}

std::string Scenario::resolved_yaml() const {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::BeginMap;
  emit_settings(out, *this);
  out << YAML::Key << "trajectory" << YAML::Value;
  emit_generator(out, trajectory);
  out << YAML::Key << "phases" << YAML::Value << YAML::BeginSeq;
  for (const PhaseSpec& p : phases) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << p.name;
    out << YAML::Key << "duration" << YAML::Value << p.duration;
    out << YAML::Key << "primary" << YAML::Value;
    emit_generator(out, p.primary);
    if (p.secondary) {
      out << YAML::Key << "secondary" << YAML::Value;
      emit_generator(out, *p.secondary);
    }
    if (p.bimanual) out << YAML::Key << "bimanual" << YAML::Value << *p.bimanual;
    if (p.mode) out << YAML::Key << "mode" << YAML::Value << std::string(ik::to_string(*p.mode));
    if (p.spring_force) {
      out << YAML::Key << "spring_force" << YAML::Value;
      emit_vec(out, *p.spring_force);
    }
    if (p.capture_relative_target) out << YAML::Key << "capture_relative_target" << YAML::Value << true;
    if (p.grasp) out << YAML::Key << "grasp" << YAML::Value << *p.grasp;
    if (p.measure) out << YAML::Key << "measure" << YAML::Value << true;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (object.type != "none") {
    out << YAML::Key << "object" << YAML::Value;
    emit_object_spec(out, object);
  }
  if (faults.any()) {
    out << YAML::Key << "faults" << YAML::Value;
    faults.emit(out);
  }
  out << YAML::Key << "expect" << YAML::Value << YAML::BeginSeq;
  for (const Expectation& e : expect) out << e.text;
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace duet::app
