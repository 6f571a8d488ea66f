#include "duet/sim/scene_object.hpp"

#include "duet/error.hpp"

namespace duet::sim {

std::unique_ptr<SceneObject> make_scene_object(const ObjectParams& params, Plant&) {
  if (params.type == "none") return nullptr;
  throw InputError("", "object.type", "no object of type '" + params.type + "' in this build");
}

}  // namespace duet::sim
