// The paper strip (E2, paper Section V-B): a one-sided elastic tendon between the hands that tears.
#include <algorithm>

#include "duet/error.hpp"
#include "duet/sim/scene_object.hpp"

namespace duet::sim {
namespace {

class Strip final : public SceneObject {
 public:
  Strip(const ObjectParams& p, Plant& plant) : p_(p) {
    const mjModel& m = plant.model();
    id_ = mj_name2id(&m, mjOBJ_TENDON, "strip");
    if (id_ < 0)
      throw InputError("", "object.type",
                       "strip: the scene has no tendon 'strip' (use model: {mjcf: models/e2_strip.xml})");
    if (p.stiffness <= 0.0) throw InputError("", "object.stiffness", "strip: stiffness must be > 0 N/m");
    switch_spring(plant, false, 0.2f);
  }

  void set_grasp(Plant& plant, bool on) override {
    if (torn_) return;  // a torn strip stays torn
    fig_.grasped = on;
    if (on) {
      L0_ = plant.data().ten_length[id_];
      plant.mutable_model().tendon_lengthspring[id_] = L0_;
    }
    switch_spring(plant, on, on ? 1.0f : 0.2f);
  }

  void update(Plant& plant, double t) override {
    mjModel& m = plant.mutable_model();
    const mjData& d = plant.data();
    fig_.slack = false;
    fig_.force = 0.0;
    if (!fig_.grasped || torn_) return;
    // what the tendon spring applied during the last step (ten_length, ten_velocity are that step's)
    const double L = d.ten_length[id_];
    const double T = m.tendon_stiffness[id_] * (L - m.tendon_lengthspring[id_]) + m.tendon_damping[id_] * d.ten_velocity[id_];
    fig_.force = std::max(0.0, T);
    if (p_.tear_force > 0.0 && fig_.force > p_.tear_force) {
      torn_ = fig_.torn = true;
      fig_.tear_time = t;
      fig_.tear_tension = fig_.force;
      switch_spring(plant, false, 0.0f);
      return;
    }
    fig_.slack = fig_.force < p_.slack_force;
    // one-sided: no push when shorter than its rest length
    m.tendon_lengthspring[id_] = std::min(L0_, L);
  }

  const ObjectFigures& figures() const override { return fig_; }

 private:
  void switch_spring(Plant& plant, bool on, float alpha) {
    mjModel& m = plant.mutable_model();
    m.tendon_stiffness[id_] = on ? p_.stiffness : 0.0;
    m.tendon_damping[id_] = on ? p_.damping : 0.0;
    m.tendon_rgba[4 * id_ + 3] = alpha;
  }

  ObjectParams p_;
  ObjectFigures fig_;
  int id_ = -1;
  double L0_ = 0.0;
  bool torn_ = false;
};

}  // namespace

std::unique_ptr<SceneObject> make_strip(const ObjectParams& params, Plant& plant) {
  return std::make_unique<Strip>(params, plant);
}

}  // namespace duet::sim
