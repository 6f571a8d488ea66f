#pragma once
// The robot's self-collision description (models/self_collision.yaml, docs/self_collision.md) as
// core's plain CollisionSpec: the links that carry proxies, the least tree distance of a pair, the
// link pairs left out.

#include <string>

#include "duet/collision.hpp"

namespace duet::app {

// Throws InputError with file:line:column and key for a missing file, bad YAML, an unknown key or a
// value of the wrong type (the links themselves are checked against the URDF by core).
collision::CollisionSpec read_collision_spec(const std::string& path);

}  // namespace duet::app
