#pragma once
// The scenario's `object:` map (E2): which object the scene holds and its parameters, read strictly
// with the scenario's YamlReader (file:line:column and key in every error).

#include "duet/sim/scene_data.hpp"
#include "yaml_reader.hpp"

namespace duet::app {

// `node` is the value of the `object` key; `path` is "object".
sim::ObjectParams read_object_spec(const YamlReader& reader, const YAML::Node& node, const std::string& path);

// The resolved `object:` map, for scenario.yaml.
void emit_object_spec(YAML::Emitter& out, const sim::ObjectParams& params);

}  // namespace duet::app
