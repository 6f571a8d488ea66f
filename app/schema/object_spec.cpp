#include "object_spec.hpp"

#include <limits>

namespace duet::app {

sim::ObjectParams read_object_spec(const YamlReader& r, const YAML::Node& n, const std::string& path) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  r.check_map(n, path, {"type", "stiffness", "damping", "tear_force", "slack_force", "drop_distance", "friction", "mass", "force_window"});
  sim::ObjectParams p;
  p.type = r.choice(n, path, "type", "none", {"none", "strip", "boxes"});
  p.stiffness = r.number(n, path, "stiffness", p.stiffness, 0.0, 1e7);
  p.damping = r.number(n, path, "damping", p.damping, 0.0, 1e5);
  p.tear_force = r.number(n, path, "tear_force", p.tear_force, 0.0, 1e5);
  p.slack_force = r.number(n, path, "slack_force", p.slack_force, 0.0, 1e5);
  p.drop_distance = r.number(n, path, "drop_distance", p.drop_distance, 1e-4, 10.0);
  p.friction = r.number(n, path, "friction", p.friction, 0.0, 10.0);
  p.mass = r.number(n, path, "mass", p.mass, 0.0, kInf);
  p.force_window = r.number(n, path, "force_window", p.force_window, 0.0, 1.0);
  return p;
}

void emit_object_spec(YAML::Emitter& out, const sim::ObjectParams& p) {
  out << YAML::BeginMap << YAML::Key << "type" << YAML::Value << p.type;
  out << YAML::Key << "stiffness" << YAML::Value << p.stiffness << YAML::Key << "damping" << YAML::Value << p.damping << YAML::Key << "tear_force" << YAML::Value
      << p.tear_force << YAML::Key << "slack_force" << YAML::Value << p.slack_force;
  out << YAML::Key << "drop_distance" << YAML::Value << p.drop_distance << YAML::Key << "friction" << YAML::Value
      << p.friction << YAML::Key << "mass" << YAML::Value << p.mass << YAML::Key << "force_window" << YAML::Value
      << p.force_window << YAML::EndMap;
}

}  // namespace duet::app
