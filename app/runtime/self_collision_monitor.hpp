#pragma once
// The self-collision figures of a run (docs/self_collision.md): the smallest proxy distance and its
// pair at the reference (FK of q_ref) and at the plant (the measured joint angles of the QP's joints,
// the other joints at their held values), and the plant's self-contacts (MuJoCo's, on the same
// proxies). Allocates nothing per cycle.

#include <memory>

#include "cycle_record.hpp"
#include "duet/collision.hpp"
#include "duet/sim/plant.hpp"

namespace duet::app {

class SelfCollisionMonitor {
 public:
  // `model` and `cm` must outlive the monitor
  SelfCollisionMonitor(const RobotModel& model, const collision::CollisionModel& cm);
  // into r.self_collision
  void measure(const Eigen::Ref<const VectorXd>& q_ref, const Eigen::Ref<const VectorXd>& q_plant,
               const sim::Plant& plant, SelfCollisionFigures& out);

 private:
  const RobotModel& model_;
  const collision::CollisionModel& cm_;
  RobotData data_;
  collision::CollisionData cd_;
  VectorXd zero_;
};

}  // namespace duet::app
