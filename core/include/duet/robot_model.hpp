#pragma once
// The robot as core sees it (SPEC §1-2): a kinematic tree read from the URDF with urdfdom, reduced
// to a chosen list of active joints (the QP's 19: torso, right arm, left arm). Every other movable
// joint is held at a given value and folded into the fixed tree, so the algorithms below run on the
// active joints only. The URDF's root link is the world frame W of the model (the robot's base).
//
// Model / data split (as Pinocchio): RobotModel is built once and never changes; RobotData holds
// every buffer, sized once; the algorithms are free functions and allocate nothing per call.
//
// CONTRACT (shared with the controller; extend, do not break). Spatial 6-vectors are [linear;
// angular], both expressed in W ("world-aligned"), linear parts taken at the frame's origin.

#include <map>
#include <string>
#include <vector>

#include "duet/types.hpp"

namespace duet {

class RobotModel {
 public:
  // Reads `urdf_path`. `active_joints` become the degrees of freedom, in that order. Joints not
  // listed are held at `held` (by name; 0 when not given). Throws InputError naming the file and the
  // element for a missing file, malformed URDF, unknown joint or an active joint that is fixed.
  static RobotModel from_urdf(const std::string& urdf_path, const std::vector<std::string>& active_joints,
                              const std::map<std::string, double>& held = {});

  int nv() const;  // number of active joints (= nq: all active joints are 1-DoF)
  const std::vector<std::string>& joint_names() const;
  // Frames are the URDF's links, by name. Throws InputError for an unknown name.
  int frame_id(const std::string& name) const;
  bool has_frame(const std::string& name) const;

  // limits of the active joints, from the URDF (<limit lower upper effort velocity>)
  const VectorXd& q_low() const;
  const VectorXd& q_high() const;
  const VectorXd& tau_max() const;   // effort
  const VectorXd& qd_max() const;    // velocity

  Vector3d gravity{0.0, 0.0, -9.81};

  // the implementation's tree (bodies, joint axes, fixed transforms, spatial inertias) follows
};

struct RobotData {
  explicit RobotData(const RobotModel& model);
  MatrixXd M;    // nv×nv joint-space inertia, after crba()
  VectorXd h;    // nv bias: Coriolis + centrifugal + gravity, after nonlinear_effects()
  VectorXd tau;  // nv, after rnea()
  // the implementation's buffers follow
};

// Poses and velocities of every body for (q, v). Call before the frame functions below.
void forward_kinematics(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
                        const Eigen::Ref<const VectorXd>& v);
// X_WF of frame `frame`, after forward_kinematics.
const Isometry3d& frame_pose(const RobotModel& model, const RobotData& data, int frame);
// [v; ω] of the frame's origin, in W.
Vector6d frame_velocity(const RobotModel& model, const RobotData& data, int frame);
// J_WF_W (6×nv): [v; ω] = J v. Writes every column.
void frame_jacobian(const RobotModel& model, const RobotData& data, int frame, Eigen::Ref<Matrix6Xd> J);
// J̇ v: the classical acceleration [a; α] of the frame's origin at zero joint acceleration
// (a is d/dt of the origin's velocity, not the spatial acceleration).
Vector6d frame_acceleration_bias(const RobotModel& model, const RobotData& data, int frame);
// M(q) by the composite-rigid-body algorithm, into data.M.
void crba(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q);
// h(q, v) = C(q, v) v + g(q) by RNEA at zero acceleration, into data.h.
void nonlinear_effects(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
                       const Eigen::Ref<const VectorXd>& v);
// τ = M(q) a + h(q, v) by RNEA, into data.tau.
void rnea(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
          const Eigen::Ref<const VectorXd>& v, const Eigen::Ref<const VectorXd>& a);

}  // namespace duet
