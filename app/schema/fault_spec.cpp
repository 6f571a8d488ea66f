#include "fault_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace duet::app {
namespace {

// a single map or a list of maps, each read by `one`
template <class T, class F>
std::vector<T> read_list(const YamlReader& r, const YAML::Node& node, const std::string& path, F one) {
  std::vector<T> out;
  if (node.IsMap()) {
    out.push_back(one(node, path));
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(one(node[i], path + "." + std::to_string(i)));
  } else {
    r.fail(node, path, "expected a map or a list of maps");
  }
  return out;
}

// a number for every member, or a map {name: number} of some of them; `members` pairs each name
// with where it goes
void read_per_name(const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* key,
                   const std::vector<std::pair<const char*, double*>>& members, double lo, double hi) {
  const YAML::Node node = parent[key];
  if (!node) return;
  if (node.IsScalar()) {
    const double v = r.number(parent, path, key, *members.front().second, lo, hi);
    for (const auto& [name, member] : members) *member = v;
    return;
  }
  const std::string p = YamlReader::join(path, key);
  std::vector<std::string> names;
  for (const auto& [name, member] : members) names.emplace_back(name);
  r.check_map(node, p, names);
  for (const auto& [name, member] : members) *member = r.number(node, p, name, *member, lo, hi);
}

NoiseByClass read_noise(const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* key,
                        double max) {
  NoiseByClass n;
  read_per_name(r, parent, path, key, {{"torso", &n.torso}, {"arm", &n.arm}, {"wrist", &n.wrist}}, 0.0, max);
  return n;
}

void emit_noise(YAML::Emitter& out, const char* key, const NoiseByClass& n) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "torso" << YAML::Value
      << n.torso << YAML::Key << "arm" << YAML::Value << n.arm << YAML::Key << "wrist" << YAML::Value << n.wrist
      << YAML::EndMap;
}

std::string value_name(double v) { return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf"; }

ModelError read_model_error(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  ModelError e;
  r.check_map(node, path, {"mass_scale", "payload", "friction_scale", "damping_scale"});
  read_per_name(r, node, path, "mass_scale", {{"torso", &e.mass_torso}, {"arm", &e.mass_arm}, {"wrist", &e.mass_wrist}},
                0.1, 10.0);
  read_per_name(r, node, path, "payload", {{"right", &e.payload_right}, {"left", &e.payload_left}}, 0.0, 20.0);
  e.friction_scale = r.number(node, path, "friction_scale", 1.0, 0.0, 100.0);
  e.damping_scale = r.number(node, path, "damping_scale", 1.0, 0.0, 100.0);
  return e;
}

}  // namespace

FaultSpec read_faults(const YamlReader& r, const YAML::Node& node, const std::vector<std::string>& qp_joints,
                      double duration) {
  FaultSpec f;
  // an event that starts after the run's end would silently never happen
  const auto start = [&](const YAML::Node& m, const std::string& p) {
    const double t = r.number(m, p, "start", 0.0, 0.0, 1e6);
    if (t >= duration) {
      char end[64];
      std::snprintf(end, sizeof end, "starts after the run's end (duration %g s)", duration);
      r.fail(m["start"], p + ".start", end);
    }
    return t;
  };
  const std::string path = "faults";
  r.check_map(node, path, {"noise", "latency", "drop_rate", "nonfinite", "weak_actuator", "push", "skip", "model_error"});
  if (const YAML::Node n = node["model_error"]) f.model_error = read_model_error(r, n, "faults.model_error");
  if (const YAML::Node n = node["noise"]) {
    r.check_map(n, "faults.noise", {"position", "velocity"});
    f.noise_position = read_noise(r, n, "faults.noise", "position", 0.1);
    f.noise_velocity = read_noise(r, n, "faults.noise", "velocity", 10.0);
  }
  f.latency = r.integer(node, path, "latency", 0, 0, 100);
  f.drop_rate = r.number(node, path, "drop_rate", 0.0, 0.0, 0.99);
  if (const YAML::Node n = node["nonfinite"]) {
    f.nonfinite = read_list<NonFiniteBurst>(r, n, "faults.nonfinite", [&](const YAML::Node& m, const std::string& p) {
      r.check_map(m, p, {"start", "cycles", "value"});
      NonFiniteBurst b;
      b.start = start(m, p);
      b.cycles = r.integer(m, p, "cycles", 1, 1, 1000000);
      const std::string v = r.choice(m, p, "value", "nan", {"nan", "inf", "-inf"});
      b.value = v == "nan" ? std::numeric_limits<double>::quiet_NaN()
              : v == "inf" ? std::numeric_limits<double>::infinity()
                           : -std::numeric_limits<double>::infinity();
      return b;
    });
  }
  if (const YAML::Node n = node["weak_actuator"]) {
    f.weak = read_list<WeakActuator>(r, n, "faults.weak_actuator", [&](const YAML::Node& m, const std::string& p) {
      r.check_map(m, p, {"joints", "scale"});
      WeakActuator w;
      w.scale = r.number(m, p, "scale", 1.0, 0.0, 1.0);
      if (const YAML::Node j = m["joints"]) {
        const std::string jp = p + ".joints";
        if (j.IsScalar() && j.Scalar() == "all") {
          // every joint
        } else if (j.IsSequence()) {
          for (std::size_t i = 0; i < j.size(); ++i) {
            const std::string ji = jp + "." + std::to_string(i);
            if (!j[i].IsScalar()) r.fail(j[i], ji, "expected a joint name");
            const std::string& name = j[i].Scalar();
            if (std::find(qp_joints.begin(), qp_joints.end(), name) == qp_joints.end())
              r.fail(j[i], ji, "'" + name + "' is not a joint of the controller (torso, arms, wrists)");
            w.joints.push_back(name);
          }
        } else {
          r.fail(j, jp, "expected 'all' or a list of joint names");
        }
      } else {
        r.fail(m, p, "missing key 'joints' ('all' or a list of joint names)");
      }
      return w;
    });
  }
  if (const YAML::Node n = node["push"]) {
    f.pushes = read_list<Push>(r, n, "faults.push", [&](const YAML::Node& m, const std::string& p) {
      r.check_map(m, p, {"hand", "force", "start", "duration"});
      Push u;
      u.hand = r.choice(m, p, "hand", "right", {"right", "left"}) == "right" ? sim::Hand::right : sim::Hand::left;
      if (!m["force"]) r.fail(m, p, "missing key 'force' (N, [x, y, z] in the world frame)");
      u.force = r.vector<3>(m, p, "force", Vector3d::Zero(), -1e4, 1e4);
      u.start = start(m, p);
      u.duration = r.number(m, p, "duration", 0.1, 1e-4, 1e6);
      return u;
    });
  }
  if (const YAML::Node n = node["skip"]) {
    f.skips = read_list<SkippedCycles>(r, n, "faults.skip", [&](const YAML::Node& m, const std::string& p) {
      r.check_map(m, p, {"start", "cycles"});
      SkippedCycles s;
      s.start = start(m, p);
      s.cycles = r.integer(m, p, "cycles", 1, 1, 1000000);
      return s;
    });
  }
  return f;
}

void FaultSpec::emit(YAML::Emitter& out) const {
  out << YAML::BeginMap;
  out << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
  emit_noise(out, "position", noise_position);
  emit_noise(out, "velocity", noise_velocity);
  out << YAML::EndMap;
  out << YAML::Key << "latency" << YAML::Value << latency;
  out << YAML::Key << "drop_rate" << YAML::Value << drop_rate;
  out << YAML::Key << "nonfinite" << YAML::Value << YAML::BeginSeq;
  for (const NonFiniteBurst& b : nonfinite)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "start" << YAML::Value << b.start << YAML::Key << "cycles"
        << YAML::Value << b.cycles << YAML::Key << "value" << YAML::Value << value_name(b.value) << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::Key << "weak_actuator" << YAML::Value << YAML::BeginSeq;
  for (const WeakActuator& w : weak) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "joints" << YAML::Value;
    if (w.joints.empty()) out << "all";
    else out << YAML::Flow << w.joints;
    out << YAML::Key << "scale" << YAML::Value << w.scale << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "push" << YAML::Value << YAML::BeginSeq;
  for (const Push& u : pushes) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "hand" << YAML::Value
        << (u.hand == sim::Hand::right ? "right" : "left") << YAML::Key << "force" << YAML::Value << YAML::Flow
        << YAML::BeginSeq << u.force.x() << u.force.y() << u.force.z() << YAML::EndSeq << YAML::Key << "start"
        << YAML::Value << u.start << YAML::Key << "duration" << YAML::Value << u.duration << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "skip" << YAML::Value << YAML::BeginSeq;
  for (const SkippedCycles& s : skips)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "start" << YAML::Value << s.start << YAML::Key << "cycles"
        << YAML::Value << s.cycles << YAML::EndMap;
  out << YAML::EndSeq;
  const ModelError& e = model_error;
  out << YAML::Key << "model_error" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "mass_scale" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "torso"
      << YAML::Value << e.mass_torso << YAML::Key << "arm" << YAML::Value << e.mass_arm << YAML::Key << "wrist"
      << YAML::Value << e.mass_wrist << YAML::EndMap;
  out << YAML::Key << "payload" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "right" << YAML::Value
      << e.payload_right << YAML::Key << "left" << YAML::Value << e.payload_left << YAML::EndMap;
  out << YAML::Key << "friction_scale" << YAML::Value << e.friction_scale << YAML::Key << "damping_scale"
      << YAML::Value << e.damping_scale << YAML::EndMap;
  out << YAML::EndMap;
}

}  // namespace duet::app
