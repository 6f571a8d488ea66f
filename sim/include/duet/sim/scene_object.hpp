#pragma once
// Objects the hands act on in E2 (SPEC §4, paper Section V-B): the paper strip held between the
// hands, the three boxes pressed between them. An object lives in the MJCF scene the scenario loads
// (its bodies, welds, tendons); this class is what a run sees of it:
//
//   set_grasp(plant, on)   at a phase start: grasp (e.g. activate the palm welds) or release
//   update(plant, t)       after every control cycle: measure the real force from the simulation
//                          (tendon / constraint / contact forces, never the controller), detect
//                          tearing, slack, drops
//   figures                what the run logs every cycle and summarises (ObjectFigures, and the
//                          ObjectParams it is made from, are in duet/sim/scene_data.hpp)
//
// Set-up errors throw InputError; update() never throws and allocates nothing.

#include <memory>
#include <string>

#include "duet/sim/plant.hpp"
#include "duet/sim/scene_data.hpp"
#include "duet/types.hpp"

namespace duet::sim {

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

// The paper strip of models/e2_strip.xml: the spatial tendon "strip" from r_ee to l_ee.
//   grasp:   rest length L0 := the tendon's length now; spring k = params.stiffness switched on
//   tension  T = k·(L − L_s) + b·L̇, what MuJoCo's tendon spring applied in the last step; the
//            spring is one-sided (paper does not push): when L < L0 its rest length follows L
//   tear     T > tear_force: the spring is removed and the tendon hidden; the time and T are kept
//   slack    grasped, not torn, T < slack_force
std::unique_ptr<SceneObject> make_strip(const ObjectParams& params, Plant& plant);

// The three boxes of models/e2_boxes.xml (bodies e2_box0..2; the middle one is soft: two halves on
// the slide joint e2_box1_spring, stiffness / damping from params when > 0). Force: the mean of the
// two hands' summed contact normal forces on the boxes (mj_contactForce over every hand–box
// contact), averaged over the last params.force_window seconds. At grasp each box's place in the
// right hand's frame (r_ee) is stored; while grasped, a box farther than drop_distance from its
// place across the pressing axis (r_ee x–y) is dropped.
std::unique_ptr<SceneObject> make_boxes(const ObjectParams& params, Plant& plant);

}  // namespace duet::sim
