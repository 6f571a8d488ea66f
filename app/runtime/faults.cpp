#include "faults.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "duet/actuator.hpp"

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

NoiseByClass read_noise(const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* key,
                        double max) {
  NoiseByClass n;
  const YAML::Node node = parent[key];
  if (!node) return n;
  const std::string p = YamlReader::join(path, key);
  if (node.IsScalar()) {
    n.torso = n.arm = n.wrist = r.number(parent, path, key, 0.0, 0.0, max);
    return n;
  }
  r.check_map(node, p, {"torso", "arm", "wrist"});
  n.torso = r.number(node, p, "torso", 0.0, 0.0, max);
  n.arm = r.number(node, p, "arm", 0.0, 0.0, max);
  n.wrist = r.number(node, p, "wrist", 0.0, 0.0, max);
  return n;
}

double class_sigma(const NoiseByClass& n, const std::string& joint) {
  if (joint.rfind("torso_", 0) == 0) return n.torso;
  if (joint.find("_wrist_") != std::string::npos) return n.wrist;
  return n.arm;
}

void emit_noise(YAML::Emitter& out, const char* key, const NoiseByClass& n) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "torso" << YAML::Value
      << n.torso << YAML::Key << "arm" << YAML::Value << n.arm << YAML::Key << "wrist" << YAML::Value << n.wrist
      << YAML::EndMap;
}

std::string value_name(double v) { return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf"; }

}  // namespace

bool in_window(double start, int cycles, std::int64_t k, double dt) {
  const auto first = static_cast<std::int64_t>(std::llround(start / dt));
  return k >= first && k < first + cycles;
}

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
  r.check_map(node, path, {"noise", "latency", "drop_rate", "nonfinite", "weak_actuator", "push", "skip"});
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
  out << YAML::EndMap;
}

// ---- sensors -------------------------------------------------------------------------------------

SensorChannel::SensorChannel(const FaultSpec& spec, const std::vector<std::string>& joints, std::uint64_t seed,
                             double dt)
    : spec_(spec), dt_(dt), rng_(seed) {
  const auto n = static_cast<Eigen::Index>(joints.size());
  sigma_q_.resize(n);
  sigma_qd_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    sigma_q_[i] = class_sigma(spec.noise_position, joints[static_cast<std::size_t>(i)]);
    sigma_qd_[i] = class_sigma(spec.noise_velocity, joints[static_cast<std::size_t>(i)]);
  }
  ring_q_.assign(static_cast<std::size_t>(spec.latency) + 1, VectorXd::Zero(n));
  ring_qd_.assign(static_cast<std::size_t>(spec.latency) + 1, VectorXd::Zero(n));
  last_q_.setZero(n);
  last_qd_.setZero(n);
}

unsigned SensorChannel::read(std::int64_t k, const VectorXd& q_true, const VectorXd& qd_true, VectorXd& q,
                             VectorXd& qd) {
  unsigned flags = 0;
  // what the encoders measure now: the true state plus noise
  const std::size_t slots = ring_q_.size();
  VectorXd& nq = ring_q_[static_cast<std::size_t>(k) % slots];
  VectorXd& nqd = ring_qd_[static_cast<std::size_t>(k) % slots];
  nq = q_true;
  nqd = qd_true;
  for (Eigen::Index i = 0; i < nq.size(); ++i) {
    if (sigma_q_[i] > 0.0) nq[i] += sigma_q_[i] * normal_(rng_);
    if (sigma_qd_[i] > 0.0) nqd[i] += sigma_qd_[i] * normal_(rng_);
  }
  // what reaches the controller: the measurement of `latency` cycles ago (the oldest before that
  // many cycles have passed), unless the packet is lost
  const std::int64_t from = std::max<std::int64_t>(0, k - spec_.latency);
  const bool dropped = spec_.drop_rate > 0.0 && uniform_(rng_) < spec_.drop_rate && have_last_;
  if (dropped) {
    flags |= kFaultDropped;
  } else {
    last_q_ = ring_q_[static_cast<std::size_t>(from) % slots];
    last_qd_ = ring_qd_[static_cast<std::size_t>(from) % slots];
    have_last_ = true;
  }
  q = last_q_;
  qd = last_qd_;
  for (const NonFiniteBurst& b : spec_.nonfinite) {
    if (in_window(b.start, b.cycles, k, dt_)) {
      q.setConstant(b.value);
      qd.setConstant(b.value);
    }
  }
  if (!q.allFinite() || !qd.allFinite()) flags |= kFaultNonFinite;
  return flags;
}

// ---- actuators -----------------------------------------------------------------------------------

ActuatorFaults::ActuatorFaults(const FaultSpec& spec, const std::vector<std::string>& joints,
                               const VectorXd& tau_max, const VectorXd& qd_max, double tn_knee)
    : tau_max_(tau_max), qd_max_(qd_max), c_(VectorXd::Constant(tau_max.size(), tn_knee)) {
  for (const WeakActuator& w : spec.weak) {
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (w.joints.empty() || std::find(w.joints.begin(), w.joints.end(), joints[i]) != w.joints.end()) {
        tau_max_[static_cast<Eigen::Index>(i)] *= w.scale;
        active_ = true;
      }
    }
  }
  low_.setZero(tau_max.size());
  high_.setZero(tau_max.size());
}

bool ActuatorFaults::apply(const VectorXd& qd_true, VectorXd& tau) {
  if (!active_) return false;
  torque_limits(tau_max_, qd_max_, c_, qd_true, low_, high_);
  bool cut = false;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    const double t = std::clamp(tau[i], low_[i], high_[i]);
    cut = cut || t != tau[i];
    tau[i] = t;
  }
  return cut;
}

// ---- pushes --------------------------------------------------------------------------------------

PushFaults::PushFaults(const FaultSpec& spec, const sim::Plant& plant) : spec_(spec) {
  const mjModel& m = plant.model();
  body_[0] = m.site_bodyid[plant.site_id(sim::Hand::right)];
  body_[1] = m.site_bodyid[plant.site_id(sim::Hand::left)];
}

bool PushFaults::apply(sim::Plant& plant, double t) {
  if (spec_.pushes.empty()) return false;
  mjData& d = plant.mutable_data();
  bool acting = false;
  for (int h = 0; h < 2; ++h) {
    Vector3d f = Vector3d::Zero(), torque = Vector3d::Zero();
    for (const Push& u : spec_.pushes) {
      if (static_cast<int>(u.hand) != h || t < u.start || t >= u.start + u.duration) continue;
      // the force acts at the hand frame's origin: at the body's centre of mass, plus its moment
      const int site = plant.site_id(u.hand);
      const Vector3d r = Eigen::Map<const Vector3d>(d.site_xpos + 3 * site) -
                         Eigen::Map<const Vector3d>(d.xipos + 3 * body_[h]);
      f += u.force;
      torque += r.cross(u.force);
      acting = true;
    }
    double* x = d.xfrc_applied + 6 * body_[h];
    for (int i = 0; i < 3; ++i) {
      x[i] = f[i];
      x[3 + i] = torque[i];
    }
  }
  return acting;
}

void PushMonitor::sample(double t, double error_right, double error_left) {
  for (std::size_t i = 0; i < spec_.pushes.size(); ++i) {
    const Push& u = spec_.pushes[i];
    Figures& f = figures_[i];
    const double e = u.hand == sim::Hand::right ? error_right : error_left;
    const double end = u.start + u.duration;
    if (t < u.start) {
      if (t >= u.start - 0.5) f.baseline = std::max(f.baseline, e);
      continue;
    }
    if (f.recovery_time) continue;
    if (e > f.excursion) {
      f.excursion = e;
      f.excursion_time = t;
    }
    if (t < end) continue;
    // recovered: back under the baseline + 1 mm and staying there for 0.1 s
    double& since = below_since_[i];
    if (e <= f.baseline + 1e-3) {
      if (since < 0.0) since = t;
      if (t - since >= 0.1) f.recovery_time = since - end;
    } else {
      since = -1.0;
    }
  }
}

}  // namespace duet::app
