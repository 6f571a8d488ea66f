#pragma once
// The plain data of the scene that a scenario's reader and a run's reports use without MuJoCo:
// which hand, a scene object's parameters (the scenario's `object:` map) and the figures it reports
// each cycle. No MuJoCo header: the plant (plant.hpp) and the objects (scene_object.hpp) include
// this one.

#include <string>

namespace duet::sim {

enum class Hand { right, left };  // right = arm A (primary), left = arm B (secondary)

struct ObjectParams {
  std::string type = "none";  // none | strip | boxes
  // the object's own parameters, filled by app/schema/object_spec.cpp from the scenario's `object:` map
  double stiffness = 0.0;        // N/m (strip: its elastic stiffness, the tendon spring k_object;
                                 //      boxes: the soft middle box's spring, 0 = as in the scene)
  double damping = 0.0;          // N·s/m (strip: the tendon's damping while grasped; boxes: the soft
                                 //        box's spring damping, 0 = as in the scene)
  double tear_force = 0.0;       // N   (strip: tension above which it tears; 0 = never)
  double slack_force = 0.0;      // N   (strip: tension below which it counts as slack)
  double drop_distance = 0.05;   // m   (boxes: a box this far from its place between the hands is dropped)
  double friction = 1.0;         // palm–object sliding friction (boxes: set on the boxes and the hands)
  double mass = 0.0;             // kg per box, 0 = as in the scene
  double force_window = 0.0;     // s   (boxes: the force is the mean over this window, a force sensor's
                                 //      bandwidth; 0 = the force of the last step alone)
};

struct ObjectFigures {
  double force = 0.0;   // N: the strip's tension or the pressing force of the hands on the boxes
  bool grasped = false;
  bool torn = false;
  double tear_time = -1.0;  // s, -1 when not torn
  bool slack = false;       // this cycle
  bool dropped = false;
  double drop_time = -1.0;
  double tear_tension = 0.0;  // N: the strip's tension in the cycle it tore
  double force_right = 0.0;   // N: boxes: normal force of the right hand on the boxes
  double force_left = 0.0;    // N: boxes: normal force of the left hand on the boxes
  double force_raw = 0.0;     // N: boxes: this step's force, before the force_window average
  double displacement = 0.0;      // m: boxes: the largest distance of a box from its place across the
                                  //    pressing axis (r_ee x–y), this cycle, while grasped
  double max_displacement = 0.0;  // m: boxes: the largest displacement since the grasp
};

}  // namespace duet::sim
