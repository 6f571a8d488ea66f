// Three boxes pressed between the hands (E2, paper Section V-B): pressing force from MuJoCo's
// contact forces (averaged over a short window), the soft middle box's spring from the scenario,
// drop detection across the pressing axis in the right hand's frame.
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "duet/error.hpp"
#include "duet/sim/scene_object.hpp"

namespace duet::sim {
namespace {

constexpr int kBoxes = 3;
enum Side : signed char { kNone = 0, kRight = 1, kLeft = 2, kBox = 3 };

bool in_subtree(const mjModel& m, int body, int root) {
  for (int b = body; b > 0; b = m.body_parentid[b])
    if (b == root) return true;
  return false;
}

class Boxes final : public SceneObject {
 public:
  Boxes(const ObjectParams& p, Plant& plant) : p_(p) {
    mjModel& m = plant.mutable_model();
    const int r_hand = mj_name2id(&m, mjOBJ_BODY, "r_hand"), l_hand = mj_name2id(&m, mjOBJ_BODY, "l_hand");
    if (r_hand < 0 || l_hand < 0) throw InputError("", "object.type", "boxes: the scene has no bodies r_hand / l_hand");
    for (int i = 0; i < kBoxes; ++i) {
      const std::string name = "e2_box" + std::to_string(i);
      body_[i] = mj_name2id(&m, mjOBJ_BODY, name.c_str());
      if (body_[i] < 0)
        throw InputError("", "object.type",
                         "boxes: the scene has no body '" + name + "' (use model: {mjcf: models/e2_boxes.xml})");
      if (p.mass > 0.0) {  // scale mass and inertia together (a box of the same shape), halves alike
        double total = 0.0;
        for (int b = 0; b < m.nbody; ++b)
          if (in_subtree(m, b, body_[i])) total += m.body_mass[b];
        const double s = p.mass / total;
        for (int b = 0; b < m.nbody; ++b)
          if (in_subtree(m, b, body_[i])) {
            m.body_mass[b] *= s;
            for (int k = 0; k < 3; ++k) m.body_inertia[3 * b + k] *= s;
          }
      }
    }
    // the soft box's spring (a slide joint between its halves): the scenario's stiffness / damping
    spring_ = mj_name2id(&m, mjOBJ_JOINT, "e2_box1_spring");
    if (spring_ >= 0) {
      if (p.stiffness > 0.0) m.jnt_stiffness[spring_] = p.stiffness;
      if (p.damping > 0.0) m.dof_damping[m.jnt_dofadr[spring_]] = p.damping;
    }
    side_.assign(static_cast<size_t>(m.ngeom), kNone);
    for (int g = 0; g < m.ngeom; ++g) {
      const int b = m.geom_bodyid[g];
      Side s = kNone;
      for (int i = 0; i < kBoxes; ++i)
        if (in_subtree(m, b, body_[i])) s = kBox;
      if (s == kNone && in_subtree(m, b, r_hand)) s = kRight;
      if (s == kNone && in_subtree(m, b, l_hand)) s = kLeft;
      side_[static_cast<size_t>(g)] = s;
      // MuJoCo takes the larger friction of the two geoms: set both sides so that the contact has p.friction
      if (s != kNone && (m.geom_contype[g] || m.geom_conaffinity[g])) m.geom_friction[3 * g] = p.friction;
    }
    site_ = plant.site_id(Hand::right);
    // the force's averaging window: enough slots for one sample per physics step
    const double h = m.opt.timestep > 0 ? m.opt.timestep : 1e-3;
    window_t_.assign(static_cast<size_t>(p.force_window / h) + 2, 0.0);
    window_f_.assign(window_t_.size(), 0.0);
  }

  void set_grasp(Plant& plant, bool on) override {
    fig_.grasped = on;
    fig_.displacement = 0.0;
    if (!on) return;
    const mjData& d = plant.data();
    for (int i = 0; i < kBoxes; ++i) place_[i] = in_hand_frame(d, body_[i]);
  }

  void update(Plant& plant, double t) override {
    const mjModel& m = plant.model();
    mjData& d = plant.mutable_data();
    double right = 0.0, left = 0.0;
    mjtNum f[6];
    for (int c = 0; c < d.ncon; ++c) {
      const mjContact& con = d.contact[c];
      if (con.efc_address < 0) continue;
      const Side a = side_[static_cast<size_t>(con.geom1)], b = side_[static_cast<size_t>(con.geom2)];
      const bool box_a = a == kBox, box_b = b == kBox;
      if (box_a == box_b) continue;  // box–box, hand–hand or neither
      const Side hand = box_a ? b : a;
      if (hand != kRight && hand != kLeft) continue;
      mj_contactForce(&m, &d, c, f);  // f[0]: normal force, contact frame
      (hand == kRight ? right : left) += f[0];
    }
    fig_.force_right = right;
    fig_.force_left = left;
    fig_.force_raw = 0.5 * (right + left);
    fig_.force = average(t, fig_.force_raw);
    if (!fig_.grasped) return;
    // across the pressing axis (r_ee z) only: along it the boxes move by the squeeze of the soft box
    double worst = 0.0;
    for (int i = 0; i < kBoxes; ++i) worst = std::max(worst, (in_hand_frame(d, body_[i]) - place_[i]).head<2>().norm());
    fig_.displacement = worst;
    fig_.max_displacement = std::max(fig_.max_displacement, worst);
    if (!fig_.dropped && worst > p_.drop_distance) {
      fig_.dropped = true;
      fig_.drop_time = t;
    }
  }

  const ObjectFigures& figures() const override { return fig_; }

 private:
  // mean of the samples of the last force_window seconds (this one included; 0 = this sample)
  double average(double t, double f) {
    const size_t cap = window_t_.size();
    if (count_ == cap) head_ = (head_ + 1) % cap, --count_;  // full: the oldest goes (window > cap·h)
    const size_t tail = (head_ + count_) % cap;
    window_t_[tail] = t, window_f_[tail] = f, ++count_;
    while (count_ > 1 && window_t_[head_] <= t - p_.force_window) head_ = (head_ + 1) % cap, --count_;
    double sum = 0.0;
    for (size_t i = 0; i < count_; ++i) sum += window_f_[(head_ + i) % cap];
    return sum / static_cast<double>(count_);
  }

  Vector3d in_hand_frame(const mjData& d, int body) const {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d.site_xmat + 9 * site_);
    const Eigen::Map<const Vector3d> p(d.site_xpos + 3 * site_), x(d.xpos + 3 * body);
    return R.transpose() * (x - p);
  }

  ObjectParams p_;
  ObjectFigures fig_;
  std::array<int, kBoxes> body_{};
  std::array<Vector3d, kBoxes> place_{};
  std::vector<Side> side_;
  int site_ = -1;
  int spring_ = -1;  // the soft box's slide joint, -1 when the scene has none
  std::vector<double> window_t_, window_f_;  // ring buffer of the force's averaging window
  size_t head_ = 0, count_ = 0;
};

}  // namespace

std::unique_ptr<SceneObject> make_boxes(const ObjectParams& params, Plant& plant) {
  return std::make_unique<Boxes>(params, plant);
}

}  // namespace duet::sim
