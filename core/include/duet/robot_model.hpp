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
//
// Reduced tree (docs/robot-model.md): body i of the model is the child link of the i-th active
// joint in depth-first order of the URDF tree (parents before children); every link reached from
// it through fixed or held joints is merged into it (transforms composed, spatial inertias added).
// Links before the first active joint belong to the root, fixed to W. Each URDF link remains a
// frame: (body, fixed placement X_BF in that body). Body frames are the URDF joint frames (= the
// child link's frame), so a joint's axis is a constant unit vector in its body's frame.

#include <map>
#include <string>
#include <vector>

#include "duet/types.hpp"

namespace duet {

class RobotModel {
 public:
  // Reads `urdf_path`. `active_joints` become the degrees of freedom, in that order. Joints not
  // listed are held at `held` (by name; 0 when not given; entries of active joints are ignored, so
  // a whole-robot pose can be passed). Throws InputError naming the file and the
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
  // the joints' passive torques, from the URDF (<dynamics damping friction>): −damping·q̇ and a
  // dry friction of magnitude up to `friction` (N·m·s/rad, N·m); 0 where the URDF gives none
  const VectorXd& damping() const;
  const VectorXd& friction() const;

  Vector3d gravity{0.0, 0.0, -9.81};

  // ---- the implementation's tree (read by the algorithms and the tests) ----

  // One body per active joint, parents before children (body index ≠ joint index in general).
  struct Body {
    int parent = -1;         // body index of the parent, -1 = the root (fixed to W)
    int idx_v = 0;           // this joint's index in q, v, the columns of J and the rows of M
    bool prismatic = false;  // else revolute / continuous
    Matrix3d R_PJ;           // joint frame at q = 0 in the parent body: rotation ...
    Vector3d p_PJ;           // ... and origin
    Vector3d axis_J;         // unit joint axis in the body (= joint) frame
    Vector3d axis_P;         // the same axis in the parent body: R_PJ axis_J (constant)
    int axis_k = -1;         // axis_J = axis_sign e_k (k = 0, 1, 2), or -1 for a general axis
    double axis_sign = 1.0;
    bool R_PJ_identity = false;  // joint origin without rotation (rpy = 0)
    double mass = 0.0;       // the body's merged links:
    Vector3d c_B;            //   centre of mass in B
    Matrix3d I_C_B;          //   rotational inertia about the centre of mass, B's axes
    std::string joint;       // URDF joint name
    std::string link;        // URDF child link name
  };
  // A URDF link: rigidly attached to `body` (-1: the root, then X_BF is X_WF) at X_BF.
  struct Frame {
    std::string name;
    int body = -1;
    Matrix3d R_BF;
    Vector3d p_BF;
    int parent = -1;  // the frame of the URDF parent link, -1 for the root link
  };
  // A primitive of a link's URDF <collision>: placed at (R_FS, p_FS) in frame `frame` (its link).
  // size: a box's full lengths (x, y, z); a cylinder's (radius, length along z, 0); a sphere's
  // (radius, 0, 0). Meshes are not read.
  struct Shape {
    enum class Kind { Box, Cylinder, Sphere };
    Kind kind = Kind::Sphere;
    int frame = -1;
    Matrix3d R_FS;
    Vector3d p_FS;
    Vector3d size;
  };
  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<Frame>& frames() const { return frames_; }
  // the links fixed to W (the base and what is held on it, e.g. the wheels) merged into one inertia:
  // mass, centre of mass in W (c_B) and inertia about it; parent and joint fields unused
  const Body& root() const { return root_; }
  const std::vector<Shape>& collision_shapes() const { return shapes_; }  // in the file's link order
  const std::string& urdf_path() const { return urdf_path_; }

 private:
  RobotModel() = default;
  std::string urdf_path_;
  std::vector<std::string> joint_names_;
  std::vector<Body> bodies_;
  Body root_;
  std::vector<Frame> frames_;
  std::vector<Shape> shapes_;
  std::map<std::string, int> frame_ids_;
  VectorXd q_low_, q_high_, tau_max_, qd_max_, damping_, friction_;
};

struct RobotData {
  explicit RobotData(const RobotModel& model);
  MatrixXd M;    // nv×nv joint-space inertia, after crba()
  VectorXd h;    // nv bias: Coriolis + centrifugal + gravity, after nonlinear_effects()
  VectorXd tau;  // nv, after rnea()

  // ---- the implementation's buffers, one entry per body (index as RobotModel::bodies()) ----
  // A spatial inertia about W's origin in W's axes: mass m, first moment h = m c, rotational
  // inertia I_O about the origin (Featherstone 2008, ch. 2).
  struct Inertia {
    double m = 0.0;
    Vector3d h = Vector3d::Zero();
    Matrix3d I_O = Matrix3d::Zero();
  };
  // The position pass (poses, S, inertias in W) is shared: every algorithm redoes it only when
  // its q differs from the last one (exact comparison), so forward_kinematics + crba +
  // nonlinear_effects at one q place the bodies once.
  std::vector<Matrix3d> R_WB;   // body orientations
  std::vector<Vector3d> p_WB;   // body origins (= joint origins)
  std::vector<Vector6d> S;      // joint motion subspace, [linear at W's origin; angular], in W
  std::vector<Inertia> Y;       // body inertias in W (computed by the dynamics only)
  VectorXd q_placed;            // the q of R_WB, p_WB, S, Y
  bool placed = false;
  bool inertias_placed = false;
  // forward_kinematics: body spatial velocities and accelerations at q̈ = 0 without gravity
  std::vector<Vector6d> V;
  std::vector<Vector6d> A;
  // RNEA's own (so that crba / rnea leave forward_kinematics' results for the frame functions)
  std::vector<Vector6d> V_rnea, A_rnea;  // with gravity as a base acceleration
  std::vector<Vector6d> f;      // net spatial force on the subtree, about W's origin
  std::vector<Inertia> Ycrb;    // composite inertias of the subtrees, in W
  mutable std::vector<Isometry3d> X_WF;  // frame poses, filled on demand by frame_pose()
};

// Poses and velocities of every body for (q, v). Call before the frame functions below (their
// results stay valid through crba / nonlinear_effects / rnea at the same q).
// Also stores the bodies' spatial accelerations at q̈ = 0 for frame_acceleration_bias().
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
// The wrench [force; moment about W's origin] (in W) that the root must receive from outside (the
// ground, through the base) to stay still while the joints move with (q, v, q̈): A q̈ + b, gravity
// and the root's own weight included (docs/controller.md "Balance"). A's column j is the composite
// inertia of joint j's subtree times S_j; b is RNEA's root force at q̈ = 0 plus the root's weight.
// Runs crba and nonlinear_effects (data.M, data.h are theirs afterwards). Allocates nothing.
void base_wrench(const RobotModel& model, RobotData& data, const Eigen::Ref<const VectorXd>& q,
                 const Eigen::Ref<const VectorXd>& v, Eigen::Ref<Matrix6Xd> A, Eigen::Ref<Vector6d> b);
// The same from `data` as crba(q) and nonlinear_effects(q, v) left it (nothing run on it since).
void base_wrench_from_dynamics(const RobotModel& model, const RobotData& data, Eigen::Ref<Matrix6Xd> A,
                               Eigen::Ref<Vector6d> b);

}  // namespace duet
