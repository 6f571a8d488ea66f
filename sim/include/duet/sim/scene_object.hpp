#pragma once
// Objects the hands act on in E2 (SPEC §4, paper Section V-B): the paper strip held between the
// hands, the three boxes pressed between them. An object lives in the MJCF scene the scenario loads
// (its bodies, welds, tendons); this class is what a run sees of it:
//
//   set_grasp(plant, on)   at a phase start: grasp (e.g. activate the palm welds) or release
//   update(plant, t)       after every control cycle: measure the real force from the simulation
//                          (tendon / constraint / contact forces, never the controller), detect
//                          tearing, slack, drops
//   figures                what the run logs every cycle and summarises
//
// Set-up errors throw InputError; update() never throws and allocates nothing.

#include <memory>
#include <string>

#include "duet/sim/plant.hpp"
#include "duet/types.hpp"

namespace duet::sim {

struct ObjectParams {
  std::string type = "none";  // none | strip | boxes
  // the object's own parameters, filled by app/object_spec.cpp from the scenario's `object:` map
  double stiffness = 0.0;        // N/m (strip: its elastic stiffness)
  double tear_force = 0.0;       // N   (strip: tension above which it tears)
  double slack_force = 0.0;      // N   (strip: tension below which it counts as slack)
  double drop_distance = 0.05;   // m   (boxes: a box this far from its place between the hands is dropped)
  double friction = 1.0;         // palm–object friction
  double mass = 0.0;             // kg per box
};

struct ObjectFigures {
  double force = 0.0;   // N: the strip's tension or the pressing force of the hands on the boxes
  bool grasped = false;
  bool torn = false;
  double tear_time = -1.0;  // s, -1 when not torn
  bool slack = false;       // this cycle
  bool dropped = false;
  double drop_time = -1.0;
};

class SceneObject {
 public:
  virtual ~SceneObject() = default;
  virtual void set_grasp(Plant& plant, bool on) = 0;
  virtual void update(Plant& plant, double t) = 0;
  virtual const ObjectFigures& figures() const = 0;
};

// The object of `params.type` in the plant's scene (nullptr for "none"). Throws InputError when the
// scene lacks the object's bodies, naming the scene file and what is missing.
std::unique_ptr<SceneObject> make_scene_object(const ObjectParams& params, Plant& plant);

}  // namespace duet::sim
