#pragma once
// The workload of `duet bench cycle` and of the cycle benchmark (tests/bench/bench_cycle.cpp); part
// of the program, not of the installed API. One full control cycle of the 19-DoF QP in `constrained`
// mode — model update, QP build, solve, integration (BimanualIK::step) and the torque stabilizer —
// on a recorded trajectory: the Table I sine (0.35 m, 10°, phases 0, π/8, π/4) at 0.05 Hz, recorded
// once for `duration` seconds around the home pose, so that the timed cycles include the stretch
// where the command leaves the workspace and constraints are active. The plant is perfect tracking
// with a small fixed measurement offset.

#include <vector>

#include "duet/control/stabilizer.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "duet/robot_model.hpp"

namespace duet::app {

class CycleWorkload {
 public:
  // `blocks`: constraint blocks beyond the built-in ones (the self-collision rows)
  CycleWorkload(const RobotModel& model, const Eigen::Ref<const VectorXd>& q_home, const ik::IKSettings& settings,
                double duration = 20.0, ik::ConstraintBlocks blocks = {});
  int size() const { return static_cast<int>(targets_.size()); }
  // restart the trajectory (reference at home)
  void restart();
  // cycle k of the recording: IK step + stabilizer; returns the IK's report
  const ik::CycleReport& cycle(int k);
  const ik::BimanualIK& ik() const { return ik_; }

 private:
  ik::BimanualIK ik_;
  control::InverseDynamicsStabilizer stabilizer_;
  VectorXd q_home_, q_meas_, qd_meas_, tau_;
  std::vector<ik::HandTargets> targets_;
};

}  // namespace duet::app
