#include "duet/sim/scene_object.hpp"

#include "duet/error.hpp"

namespace duet::sim {

std::unique_ptr<SceneObject> make_scene_object(const ObjectParams& params, Plant& plant) {
  if (params.type == "none") return nullptr;
  if (params.type == "strip") return make_strip(params, plant);
  if (params.type == "boxes") return make_boxes(params, plant);
  throw InputError("", "object.type", "no object of type '" + params.type + "' (none, strip, boxes)");
}

}  // namespace duet::sim
