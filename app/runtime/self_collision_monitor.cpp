#include "self_collision_monitor.hpp"

namespace duet::app {

SelfCollisionMonitor::SelfCollisionMonitor(const RobotModel& model, const collision::CollisionModel& cm)
    : model_(model), cm_(cm), data_(model), cd_(cm, model.nv()), zero_(VectorXd::Zero(model.nv())) {}

void SelfCollisionMonitor::measure(const Eigen::Ref<const VectorXd>& q_ref, const Eigen::Ref<const VectorXd>& q_plant,
                                   const sim::Plant& plant, SelfCollisionFigures& out) {
  // d_ij at the reference, then at the plant's joint angles
  forward_kinematics(model_, data_, q_ref, zero_);
  collision::compute(cm_, model_, data_, cd_);
  out.d_ref = cd_.min_distance();
  out.pair_ref = cd_.closest;
  forward_kinematics(model_, data_, q_plant, zero_);
  collision::compute(cm_, model_, data_, cd_);
  out.d_plant = cd_.min_distance();
  out.pair_plant = cd_.closest;
  if (cd_.closest >= 0) {
    // the surfaces' closest points: the axes' moved out by the radii along the normal
    const collision::PairDistance& p = cd_.pairs[cd_.closest];
    const collision::Pair& pair = cm_.pairs()[cd_.closest];
    out.p_a_plant = p.x_a + cm_.proxies()[pair.a].radius * p.n;
    out.p_b_plant = p.x_b - cm_.proxies()[pair.b].radius * p.n;
  }
  out.contacts = plant.self_contacts();
}

}  // namespace duet::app
