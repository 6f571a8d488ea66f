#include "settings_table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "duet/error.hpp"
#include "duet/so3.hpp"
#include "paths.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// N contiguous doubles of the scenario (a scalar, a Vector3d, a Vector6d or a segment of one)
using Doubles = double* (*)(Scenario&);

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

std::string closed_range(double min, double max) { return "[" + fmt(min) + ", " + fmt(max) + "]"; }

// A row of `n` numbers (n = 1: a scalar; 3, 6 or 8: a list, or a scalar broadcast), each in
// [min, max] in the file's unit; the member holds value × scale. `off` (n = 1 only): a word that
// stands for ∞ (no limit).
Setting numbers(const char* key, int n, Doubles at, double min, double max, const char* unit, const char* doc,
                double scale = 1.0, const char* off = nullptr) {
  if (n != 1 && n != 3 && n != 6 && n != 8) throw std::logic_error(std::string(key) + ": numbers() reads 1, 3, 6 or 8");
  Setting st;
  st.key = key;
  st.unit = unit;
  st.range = closed_range(min, max) + (n > 1 ? " ×" + std::to_string(n) : "") + (off ? std::string(", or ") + off : "");
  st.doc = doc;
  st.read = [=](const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* k, Scenario& s) {
    double* v = at(s);
    const YAML::Node node = parent[k];
    if (off && node.IsScalar() && node.Scalar() == off) {
      std::fill(v, v + n, kInf);
    } else if (off) {
      try {
        v[0] = *r.number(parent, path, k, min, max) * scale;
      } catch (const InputError& e) {  // the same message, naming the word too
        const std::string prefix = InputError(e.where(), e.key(), "").what();
        throw InputError(e.where(), e.key(), std::string(e.what()).substr(prefix.size()) + ", or " + off);
      }
    } else if (n == 1) {
      v[0] = *r.number(parent, path, k, min, max) * scale;
    } else if (n == 3) {
      Eigen::Map<Vector3d> m(v);
      m = *r.vector<3>(parent, path, k, min, max) * scale;
    } else if (n == 6) {
      Eigen::Map<Vector6d> m(v);
      m = *r.vector<6>(parent, path, k, min, max) * scale;
    } else {
      Eigen::Map<Eigen::Matrix<double, 8, 1>> m(v);
      m = *r.vector<8>(parent, path, k, min, max) * scale;
    }
  };
  st.emit = [=](YAML::Emitter& out, const Scenario& s) {
    const double* v = at(const_cast<Scenario&>(s));  // read only
    const auto value = [&](double x) {
      if (off && std::isinf(x)) out << off;
      else out << x / scale;
    };
    if (n == 1) {
      value(v[0]);
      return;
    }
    out << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < n; ++i) value(v[i]);
    out << YAML::EndSeq;
  };
  return st;
}

// `st` takes the value of `followed` (the same number of doubles, `n`) when the file omits it
Setting following(Setting st, const char* followed, int n, Doubles from, Doubles to) {
  st.follows = followed;
  st.follow = [=](Scenario& s) { std::copy(from(s), from(s) + n, to(s)); };
  return st;
}

template <class T>
Setting integer(const char* key, T* (*at)(Scenario&), double min, double max, const char* doc) {
  Setting st;
  st.key = key;
  st.range = closed_range(min, max);
  st.doc = doc;
  st.read = [=](const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* k, Scenario& s) {
    const double x = *r.number(parent, path, k, min, max);
    if (x != std::floor(x)) r.fail(parent[k], YamlReader::join(path, k), "expected an integer in " + closed_range(min, max));
    *at(s) = static_cast<T>(x);
  };
  st.emit = [=](YAML::Emitter& out, const Scenario& s) { out << *at(const_cast<Scenario&>(s)); };
  return st;
}

Setting flag(const char* key, bool* (*at)(Scenario&), const char* doc) {
  Setting st;
  st.key = key;
  st.range = "true | false";
  st.doc = doc;
  st.read = [=](const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* k, Scenario& s) {
    *at(s) = r.boolean(parent, path, k, false);
  };
  st.emit = [=](YAML::Emitter& out, const Scenario& s) { out << *at(const_cast<Scenario&>(s)); };
  return st;
}

// a string; `file`: a data file that must exist (found as app/schema/paths.cpp's data_path finds it)
Setting text(const char* key, std::string* (*at)(Scenario&), const char* doc, bool file = false) {
  Setting st;
  st.key = key;
  st.range = file ? "a file" : "text";
  st.doc = doc;
  st.read = [=](const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* k, Scenario& s) {
    const std::string v = r.string(parent, path, k, "");
    if (file && !std::filesystem::exists(data_path(v))) r.fail(parent[k], YamlReader::join(path, k), "no such file: " + v);
    *at(s) = v;
  };
  st.emit = [=](YAML::Emitter& out, const Scenario& s) { out << *at(const_cast<Scenario&>(s)); };
  return st;
}

template <class E>
std::string choice_list(const std::vector<std::pair<const char*, E>>& names) {
  std::string list;
  for (const auto& [name, value] : names) list += (list.empty() ? "" : " | ") + std::string(name);
  return list;
}

template <class E>
E read_choice(const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* key,
              const std::vector<std::pair<const char*, E>>& names) {
  const std::string v = r.string(parent, path, key, "");
  for (const auto& [name, value] : names)
    if (v == name) return value;
  r.fail(parent[key], YamlReader::join(path, key), "'" + v + "' is not one of: " + choice_list(names));
}

template <class E>
Setting choice(const char* key, E* (*at)(Scenario&), const std::vector<std::pair<const char*, E>>& names,
               const char* doc) {
  Setting st;
  st.key = key;
  st.range = choice_list(names);
  st.doc = doc;
  st.read = [=](const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* k, Scenario& s) {
    *at(s) = read_choice(r, parent, path, k, names);
  };
  st.emit = [=](YAML::Emitter& out, const Scenario& s) {
    for (const auto& [name, value] : names)
      if (value == *at(const_cast<Scenario&>(s))) out << name;
  };
  return st;
}

// `st` read as another name of `target`: never written; the reference names the key it stands for
Setting alias(Setting st, const char* target) {
  st.alias_of = target;
  return st;
}

// ik.relative_target: `home` (T captured from the home posture) or {position: m, orientation_deg: a
// rotation vector in degrees}
Setting relative_target() {
  Setting st;
  st.key = "ik.relative_target";
  st.range = "home, or {position: 3 m, orientation_deg: 3 deg}";
  st.doc = "d*: the relative transform T = X_AB* the band is about (27); home: that of the home posture";
  st.read = [](const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* k, Scenario& s) {
    const YAML::Node t = parent[k];
    if (t.IsScalar() && t.Scalar() == "home") {
      s.ik.relative_target.reset();
      return;
    }
    const std::string full = YamlReader::join(path, k);
    r.check_map(t, full, {"position", "orientation_deg"});
    Isometry3d T = Isometry3d::Identity();
    T.translation() = r.vector<3>(t, full, "position", Vector3d::Zero(), -2.0, 2.0);
    T.linear() = so3::exp(r.vector<3>(t, full, "orientation_deg", Vector3d::Zero(), -180.0, 180.0) * kDeg);
    s.ik.relative_target = T;
  };
  st.emit = [](YAML::Emitter& out, const Scenario& s) {
    if (!s.ik.relative_target) {
      out << "home";
      return;
    }
    const Vector3d p = s.ik.relative_target->translation();
    const Vector3d r = so3::log(s.ik.relative_target->linear()) / kDeg;
    out << YAML::BeginMap << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << p.x() << p.y()
        << p.z() << YAML::EndSeq << YAML::Key << "orientation_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << r.x() << r.y() << r.z() << YAML::EndSeq << YAML::EndMap;
  };
  return st;
}

std::vector<Setting> top_and_model_rows() {
  Setting name = text("name", [](Scenario& s) { return &s.name; }, "run name (results folder `runs/<name>-<time>`)");
  name.range = "text";
  return {
      name,
      text("description", [](Scenario& s) { return &s.description; }, "free text"),
      integer<std::uint64_t>("seed", [](Scenario& s) { return &s.seed; }, 0, 4294967295.0,
                             "seed of every random choice in the run"),
      numbers("duration", 1, [](Scenario& s) { return &s.duration; }, 1e-3, 1e6, "s", "simulated time"),
      text("model.mjcf", [](Scenario& s) { return &s.mjcf; }, "MuJoCo scene of the plant", true),
      text("model.urdf", [](Scenario& s) { return &s.urdf; }, "the robot for the controller (single source of kinematics)",
           true),
      text("model.home", [](Scenario& s) { return &s.home; }, "home posture, joint → value", true),
      text("model.self_collision", [](Scenario& s) { return &s.self_collision_model; },
           "self-collision proxies and pairs (docs/self_collision.md)", true),
      numbers("control.dt", 1, [](Scenario& s) { return &s.ik.dt; }, 1e-4, 0.02, "s", "controller period Δt"),
      integer<int>("control.substeps", [](Scenario& s) { return &s.substeps; }, 1, 100,
                   "plant steps per control cycle (plant timestep = dt / substeps)"),
      flag("plant.self_contacts", [](Scenario& s) { return &s.plant_self_contacts; },
           "the plant checks the arm, torso, head and hand self-contact pairs of the MJCF (docs/self_collision.md); "
           "false: none (the plant as it was without them)"),
  };
}

std::vector<Setting> ik_task_rows() {
  return {
      choice<ik::Mode>("ik.method", [](Scenario& s) { return &s.ik.mode; }, method_names(),
                       "the bimanual formulation (docs/comparison.md): the paper's band rows (21)-(22) "
                       "(constrained), the relative pose only in the objective (weighted), the task-priority "
                       "hierarchy with the relative Jacobian (nullspace), a velocity-level box on ḋ "
                       "(velocity_box), a two-level lexicographic QP (hierarchical)"),
      alias(choice<ik::Mode>("ik.mode", [](Scenario& s) { return &s.ik.mode; }, mode_names(),
                             "the older name of `ik.method`: constrained, or task (= weighted)"),
            "ik.method"),
      flag("ik.bimanual", [](Scenario& s) { return &s.ik.bimanual; }, "secondary target = primary ∘ T (27)"),
      relative_target(),
      numbers("ik.tolerance.position", 3, [](Scenario& s) { return s.ik.delta_d.data(); }, 1e-5, 1.0, "m",
              "Δd_p (Table II)"),
      numbers("ik.tolerance.orientation_deg", 3, [](Scenario& s) { return s.ik.delta_d.data() + 3; }, 1e-3, 90.0, "deg",
              "Δd_o (Table II)", kDeg),
      numbers("ik.damper.omega_n", 1, [](Scenario& s) { return &s.ik.omega_n; }, 1e-3, 1e4, "rad/s",
              "ω_n of the band's damper (5)-(6); the joint limits' too unless `ik.joint_limits.omega_n` is given"),
      numbers("ik.damper.xi", 1, [](Scenario& s) { return &s.ik.xi; }, 1.0, 100.0, "",
              "ξ of (5)-(6); the joint limits' too unless `ik.joint_limits.xi` is given"),
      numbers("ik.damper.stabilizer_ratio", 1, [](Scenario& s) { return &s.damper_stabilizer_ratio; }, 1.0, 100.0, "",
              "the band's and the joint limits' ω_n at most the slowest stabilizer ω (stabilizer.omega, "
              "stabilizer.omega_torso) / this: the reference brakes no faster than the plant can follow "
              "(docs/fidelity.md \"The dampers and the stabilizer\")",
              1.0, "off"),
      numbers("ik.gains.K", 6, [](Scenario& s) { return s.ik.K.data(); }, 0.0, 1e6, "1/s²",
              "PD task law (26), [position; orientation]"),
      numbers("ik.gains.D", 6, [](Scenario& s) { return s.ik.D.data(); }, 0.0, 1e4, "1/s", "PD task law (26)"),
      numbers("ik.weights.task", 6, [](Scenario& s) { return s.ik.W1_primary.data(); }, 0.0, 1e6, "",
              "W1 (29) of the primary hand; the secondary's too unless `ik.weights.task_secondary` is given"),
      following(numbers("ik.weights.task_secondary", 6, [](Scenario& s) { return s.ik.W1_secondary.data(); }, 0.0, 1e6,
                        "", "W1 (29) of the secondary hand"),
                "ik.weights.task", 6, [](Scenario& s) { return s.ik.W1_primary.data(); },
                [](Scenario& s) { return s.ik.W1_secondary.data(); }),
      numbers("ik.weights.smoothing", 1, [](Scenario& s) { return &s.ik.W2; }, 0.0, 1e6, "", "W2 (30)"),
      numbers("ik.weights.relative", 6, [](Scenario& s) { return s.ik.W_relative.data(); }, 0.0, 1e6, "",
              "W_rel: the relative pose's PD task ‖G(X − Y) q̈ + drift − d̈_cmd‖² in the objective (31) of the QP "
              "methods, d̈_cmd = K (d*_spring − d) − D ḋ; 0 = the paper (docs/comparison.md)"),
      numbers("ik.weights.posture", 1, [](Scenario& s) { return &s.ik.W3; }, 0.0, 1e6, "",
              "weight of the null-space posture task towards home (duet's addition; 0 = the paper)"),
      numbers("ik.posture.kp", 1, [](Scenario& s) { return &s.ik.posture_kp; }, 0.0, 1e6, "1/s²",
              "posture task q̈ = Kp (q_home − q) − Kd q̇"),
      numbers("ik.posture.kd", 1, [](Scenario& s) { return &s.ik.posture_kd; }, 0.0, 1e4, "1/s", "posture task Kd"),
  };
}

std::vector<Setting> ik_constraint_rows() {
  return {
      numbers("ik.spring.force", 6, [](Scenario& s) { return s.ik.spring_f.data(); }, -1e4, 1e4, "N, N·m",
              "f of the virtual spring (23)"),
      numbers("ik.spring.stiffness", 6, [](Scenario& s) { return s.ik.spring_k.data(); }, 1e-6, 1e9, "N/m, N·m/rad",
              "k (23)"),
      numbers("ik.spring.ramp", 1, [](Scenario& s) { return &s.ik.spring_ramp; }, 0.0, 1e3, "s",
              "when f changes (a phase's `spring_force`) or the spring engages (`mode: constrained` or `bimanual: "
              "true` from neither), the f of (23) moves from its value then (0 on engaging) to the new one along a "
              "min-jerk blend over this time, so d*_spring and the band move C²; 0 = the paper's step "
              "(docs/controller.md, \"Spring ramp\")"),
      flag("ik.torque_speed.enabled", [](Scenario& s) { return &s.ik.torque_speed; }, "T-N rows (34)-(35)"),
      flag("ik.torque_speed.include_bias", [](Scenario& s) { return &s.ik.torque_include_h; },
           "M q̈ + h (exact) or the paper's literal I q̈"),
      numbers("ik.torque_speed.headroom", 1, [](Scenario& s) { return &s.ik.tn_headroom; }, 0.0, 0.9, "",
              "the QP plans on (1 − h)× the T-N curve; the stabilizer's feedback keeps h (docs/controller.md, \"Torque "
              "headroom\")"),
      numbers("ik.torque_speed.knee", 1, [](Scenario& s) { return &s.ik.tn_knee; }, 0.0, 0.99, "",
              "knee c of the T-N curve the QP plans on, every joint (the plant's own curve is in the MJCF)"),
      flag("ik.lookahead", [](Scenario& s) { return &s.ik.lookahead; }, "discrete-time look-ahead rows (docs/controller.md)"),
      choice<ik::DriftMethod>("ik.drift", [](Scenario& s) { return &s.ik.drift; }, drift_names(),
                              "(Ẋ − Ẏ)q̇ analytically or by differences (the paper)"),
      flag("ik.exact_orientation_map", [](Scenario& s) { return &s.ik.exact_orientation_map; },
           "J_l⁻¹ in the orientation rows, or (19)'s small-angle form"),
      numbers("ik.band_margin", 6, [](Scenario& s) { return s.ik.band_margin.data(); }, 0.0, 0.01, "m, rad",
              "the band's rows keep this far inside it (the discrete rows' O(Δt³) error); under half the tolerance"),
      numbers("ik.tracking_margin", 6, [](Scenario& s) { return s.tracking_margin.data(); }, 0.0, 10.0, "m/s, rad/s",
              "and tracking_margin / stabilizer.omega further: the stabilizer's lag behind the reference planned in "
              "(docs/fidelity.md)"),
      following(numbers("ik.joint_limits.omega_n", 1, [](Scenario& s) { return &s.ik.joint_omega_n; }, 1e-3, 1e4,
                        "rad/s", "ω_n of the joint-limit damper (32)-(33)"),
                "ik.damper.omega_n", 1, [](Scenario& s) { return &s.ik.omega_n; },
                [](Scenario& s) { return &s.ik.joint_omega_n; }),
      following(numbers("ik.joint_limits.xi", 1, [](Scenario& s) { return &s.ik.joint_xi; }, 1.0, 100.0, "",
                        "ξ of the joint-limit damper (32)-(33)"),
                "ik.damper.xi", 1, [](Scenario& s) { return &s.ik.xi; }, [](Scenario& s) { return &s.ik.joint_xi; }),
      numbers("ik.joint_limits.qdd_max", 1, [](Scenario& s) { return &s.ik.qdd_max; }, 1e-3, 1e6, "rad/s²",
              "|q̈| cap, intersected with the damper's bounds (docs/controller.md)", 1.0, "off"),
      numbers("ik.joint_limits.margin", 1, [](Scenario& s) { return &s.ik.joint_limit_margin; }, 0.0, 0.05, "rad",
              "the reference keeps this far inside every joint limit: room for the plant's tracking error"),
      flag("ik.joint_limits.speed", [](Scenario& s) { return &s.ik.joint_speed_limits; },
           "|q̇ + q̈Δt| ≤ (1 − headroom) q̇_max in the bounds: the reference within the actuators' speed"),
      flag("ik.self_collision.enabled", [](Scenario& s) { return &s.ik.self_collision.enabled; },
           "self-collision rows: the damper (5)-(6) on every pair's distance closer than the influence distance "
           "(docs/self_collision.md)"),
      numbers("ik.self_collision.safety_distance", 1, [](Scenario& s) { return &s.ik.self_collision.safety_distance; },
              0.0, 0.5, "m", "d_s: no control sample of the reference brings two proxies closer"),
      numbers("ik.self_collision.influence_distance", 1,
              [](Scenario& s) { return &s.ik.self_collision.influence_distance; }, 1e-3, 1.0, "m",
              "d_i > d_s: the pairs closer than this get a row"),
      numbers("ik.self_collision.omega_n", 1, [](Scenario& s) { return &s.ik.self_collision.omega_n; }, 1e-3, 1e4,
              "rad/s", "ω_n of the self-collision damper"),
      numbers("ik.self_collision.xi", 1, [](Scenario& s) { return &s.ik.self_collision.xi; }, 1.0, 100.0, "",
              "ξ of the self-collision damper"),
      flag("ik.balance.enabled", [](Scenario& s) { return &s.ik.balance.enabled; },
           "balance rows: the centre of pressure of the ground's wrench on the base, for the reference's q̈, kept "
           "inside the support polygon (docs/controller.md \"Balance\")"),
      numbers("ik.balance.margin", 1, [](Scenario& s) { return &s.ik.balance.margin; }, 0.0, 1.0, "m",
              "the centre of pressure keeps this far inside every edge of the support polygon"),
      numbers("ik.balance.support", 8, [](Scenario& s) { return s.ik.balance.support.data(); }, -10.0, 10.0, "m",
              "the support polygon on the floor, in the base frame: four vertices [x0, y0, ..., x3, y3], "
              "counter-clockwise, convex (a vertex repeated for a triangle); duet's casters and wheels"),
      numbers("ik.velocity_box.gain", 1, [](Scenario& s) { return &s.ik.velocity_box_gain; }, 1e-3, 1e3, "1/s",
              "velocity_box: λ of −λ(d − d_low) ≤ ḋ ≤ λ(d_high − d); λ dt <= 1"),
      numbers("ik.nullspace.damping", 1, [](Scenario& s) { return &s.ik.dls_damping; }, 1e-6, 10.0, "",
              "nullspace: λ_max of the damped least squares, λ² = λ_max²(1 − (σ_min/ε)²) below ε"),
      numbers("ik.nullspace.threshold", 1, [](Scenario& s) { return &s.ik.dls_threshold; }, 1e-6, 10.0, "",
              "nullspace: ε, the smallest singular value below which the inverse is damped"),
      flag("ik.nullspace.clamping_loop", [](Scenario& s) { return &s.ik.clamping_loop; },
           "nullspace: joints that leave their limits are clamped and the hierarchy solved again without them "
           "(Baerlocher & Boulic's clamping loop); false: clamped once, after the hierarchy"),
      numbers("ik.hierarchical.tolerance", 1, [](Scenario& s) { return &s.ik.hierarchy_tolerance; }, 0.0, 1.0,
              "m/s², rad/s²", "hierarchical: level 2 keeps G(X − Y) q̈ within this of level 1's optimum"),
      numbers("ik.hierarchical.regularization", 1, [](Scenario& s) { return &s.ik.hierarchy_regularization; }, 1e-12,
              1.0, "", "hierarchical: ε of level 1's ε‖q̈ − q̈_ref,pre‖² (its Hessian positive definite)"),
      numbers("ik.slack_weight", 1, [](Scenario& s) { return &s.ik.slack_weight; }, 1e-6, 1e12, "",
              "ρ: weight of the band's slack in the relaxed QP of an infeasible cycle"),
      numbers("ik.hold_damping", 1, [](Scenario& s) { return &s.ik.hold_damping; }, 0.0, 1e4, "1/s",
              "q̈_ref = −c q̇_ref in a cycle that neither QP solves"),
  };
}

std::vector<Setting> qp_and_other_rows() {
  return {
      integer<int>("ik.qp.max_iterations", [](Scenario& s) { return &s.ik.qp.max_iterations; }, 1, 1e6,
                   "active-set iterations per solve"),
      numbers("ik.qp.feasibility_tol", 1, [](Scenario& s) { return &s.ik.qp.feasibility_tol; }, 1e-15, 1e-3, "",
              "a constraint violated by less counts as satisfied"),
      numbers("ik.qp.pivot_tol", 1, [](Scenario& s) { return &s.ik.qp.pivot_tol; }, 1e-18, 1e-6, "",
              "below this a new active row is linearly dependent"),
      flag("ik.qp.float_scan", [](Scenario& s) { return &s.ik.qp.float_scan; },
           "scan the rows in single precision with a proven error bound (docs/qp.md); the answer is the same"),
      integer<int>("ik.qp.float_scan_after", [](Scenario& s) { return &s.ik.qp.float_scan_after; }, 0, 1e6,
                   "scans of one constraint matrix in double before its float copy is built"),
      numbers("stabilizer.omega", 1, [](Scenario& s) { return &s.stabilizer_omega; }, 0.0, 1e3, "rad/s",
              "torque stabilizer: K_p = ω², K_d = 2ω"),
      numbers("stabilizer.omega_torso", 1, [](Scenario& s) { return &s.stabilizer_omega_torso; }, 0.0, 1e3, "rad/s",
              "the torso joints' ω: their loop carries the upper body on the wheeled base (docs/controller.md)"),
      flag("stabilizer.friction_compensation", [](Scenario& s) { return &s.stabilizer_friction_compensation; },
           "feed the URDF's joint damping and dry friction forward on q̇_ref (docs/controller.md)"),
      flag("report.self_collision", [](Scenario& s) { return &s.report_self_collision; },
           "log and summarise the self-collision distances and the plant's self-contacts (on whenever "
           "ik.self_collision.enabled)"),
      integer<int>("log.every", [](Scenario& s) { return &s.log_every; }, 1, 1e6, "write every N-th control cycle to log.csv"),
      flag("log.joint_speeds", [](Scenario& s) { return &s.log_joint_speeds; },
           "add the plant's QP joint speeds (qd_<joint>, rad/s) to log.csv: the report then draws each torque "
           "against the T-N curve at that speed"),
      flag("log.joint_positions", [](Scenario& s) { return &s.log_joint_positions; },
           "add the reference's and the plant's QP joint positions (qref_<joint>, q_<joint>, rad) to log.csv: "
           "each joint's tracking error and its distance to its limits"),
  };
}

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> parts;
  std::istringstream in(key);
  for (std::string p; std::getline(in, p, '.');) parts.push_back(p);
  return parts;
}

// The keys of the map at `prefix` and of every map of the table below it
void check_section(const YamlReader& r, const YAML::Node& node, const std::string& prefix,
                   const std::vector<std::string>& extra) {
  std::vector<std::string> allowed, branches;
  for (const Setting& st : settings_table()) {
    if (!prefix.empty() && st.key.rfind(prefix + ".", 0) != 0) continue;
    const std::string rest = prefix.empty() ? st.key : st.key.substr(prefix.size() + 1);
    const std::string child = rest.substr(0, rest.find('.'));
    if (std::find(allowed.begin(), allowed.end(), child) == allowed.end()) allowed.push_back(child);
    if (rest.find('.') != std::string::npos && std::find(branches.begin(), branches.end(), child) == branches.end())
      branches.push_back(child);
  }
  allowed.insert(allowed.end(), extra.begin(), extra.end());
  r.check_map(node, prefix, allowed);
  for (const std::string& b : branches)
    if (const YAML::Node child = node[b]) check_section(r, child, YamlReader::join(prefix, b), {});
}

std::string cell(std::string s) {
  for (std::size_t p = s.find('|'); p != std::string::npos; p = s.find('|', p + 2)) s.replace(p, 1, "\\|");
  return s;
}

}  // namespace

const std::vector<std::pair<const char*, ik::Mode>>& method_names() {
  static const std::vector<std::pair<const char*, ik::Mode>> names{{"constrained", ik::Mode::Constrained},
                                                                   {"weighted", ik::Mode::Task},
                                                                   {"nullspace", ik::Mode::Nullspace},
                                                                   {"velocity_box", ik::Mode::VelocityBox},
                                                                   {"hierarchical", ik::Mode::Hierarchical}};
  return names;
}

const std::vector<std::pair<const char*, ik::Mode>>& mode_names() {
  static const std::vector<std::pair<const char*, ik::Mode>> names{{"task", ik::Mode::Task},
                                                                   {"constrained", ik::Mode::Constrained}};
  return names;
}

const std::vector<std::pair<const char*, ik::DriftMethod>>& drift_names() {
  static const std::vector<std::pair<const char*, ik::DriftMethod>> names{
      {"analytic", ik::DriftMethod::Analytic}, {"numerical", ik::DriftMethod::Numerical}};
  return names;
}

ik::Mode read_mode(const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* key) {
  return read_choice(r, parent, path, key, mode_names());
}

const std::vector<Setting>& settings_table() {
  static const std::vector<Setting> table = [] {
    std::vector<Setting> t;
    for (auto rows : {top_and_model_rows(), ik_task_rows(), ik_constraint_rows(), qp_and_other_rows()})
      t.insert(t.end(), rows.begin(), rows.end());
    return t;
  }();
  return table;
}

namespace {

// the map holding `key` if the file (after --set) gives it
std::optional<YAML::Node> holder(const YamlReader& r, const std::string& key) {
  const std::size_t dot = key.rfind('.');
  const std::string parent_path = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
  // through const nodes (a non-const [] would add the key); reset() rebinds (an assignment would
  // write into the node)
  YAML::Node parent = r.root();
  for (const std::string& p : parent_path.empty() ? std::vector<std::string>{} : split(parent_path)) {
    const YAML::Node& cur = parent;
    const YAML::Node next = cur[p];
    if (!next.IsDefined()) return std::nullopt;
    parent.reset(next);
  }
  const YAML::Node& map = parent;
  if (!map[leaf]) return std::nullopt;
  return parent;
}

// of an alias and its key, the one to read: a --set of one replaces the file's other; both in the
// file (or both set) is an error at the alias
bool skip_for_alias(const YamlReader& r, const Setting& st) {
  for (const Setting& other : settings_table()) {
    const bool pair = other.alias_of == st.key || (!st.alias_of.empty() && other.key == st.alias_of);
    if (!pair || !holder(r, other.key)) continue;
    if (r.overridden(other.key) && !r.overridden(st.key)) return true;
    if (r.overridden(st.key) && !r.overridden(other.key)) return false;
    const Setting& a = st.alias_of.empty() ? other : st;
    const YAML::Node map = *holder(r, a.key);
    const std::string leaf = a.key.substr(a.key.rfind('.') + 1);
    r.fail(map[leaf], a.key, "'" + a.key + "' is another name of '" + a.alias_of + "': give one of them");
  }
  return false;
}

}  // namespace

void read_settings(const YamlReader& r, const std::vector<std::string>& other_sections, Scenario& s) {
  check_section(r, r.root(), "", other_sections);
  std::vector<const Setting*> absent;
  for (const Setting& st : settings_table()) {
    const std::size_t dot = st.key.rfind('.');
    const std::string parent_path = dot == std::string::npos ? "" : st.key.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? st.key : st.key.substr(dot + 1);
    const std::optional<YAML::Node> map = holder(r, st.key);
    if (map && !skip_for_alias(r, st)) st.read(r, *map, parent_path, leaf.c_str(), s);
    else if (!map && st.follow) absent.push_back(&st);
  }
  for (const Setting* st : absent) st->follow(s);  // after every key it may follow is read
}

void emit_settings(YAML::Emitter& out, const Scenario& s) {
  std::vector<std::string> open;  // the maps opened here, outermost first
  for (const Setting& st : settings_table()) {
    if (!st.alias_of.empty()) continue;  // written under the key it stands for
    const std::vector<std::string> parts = split(st.key);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    for (; open.size() > common; open.pop_back()) out << YAML::EndMap;
    for (; open.size() + 1 < parts.size(); open.push_back(parts[open.size()]))
      out << YAML::Key << parts[open.size()] << YAML::Value << YAML::BeginMap;
    out << YAML::Key << parts.back() << YAML::Value;
    st.emit(out, s);
  }
  for (; !open.empty(); open.pop_back()) out << YAML::EndMap;
}

std::string settings_markdown() {
  const Scenario defaults;
  std::string md = "| key | default | unit | range | meaning |\n|---|---|---|---|---|\n";
  for (const Setting& st : settings_table()) {
    std::string value;
    if (!st.alias_of.empty()) {
      value = "alias of `" + st.alias_of + "`";
    } else if (!st.follows.empty()) {
      value = "`" + st.follows + "`";
    } else if (st.key == "name") {
      value = "the file's stem";
    } else {
      YAML::Emitter e;
      e.SetDoublePrecision(12);
      e << YAML::Flow;
      st.emit(e, defaults);
      value = "`" + std::string(e.c_str()) + "`";
    }
    md += "| `" + st.key + "` | " + cell(value) + " | " + cell(st.unit) + " | " + cell(st.range) + " | " + cell(st.doc) + " |\n";
  }
  return md;
}

}  // namespace duet::app
