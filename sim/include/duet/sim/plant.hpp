#pragma once
// The MuJoCo plant (SPEC §1, §7): the robot scene of models/duet_scene.xml stepped by MuJoCo 2.2.2, with
// every torque command passed through the actuator's torque–speed (T-N) curve.
//
//   τ_applied = clamp(τ_cmd, τ_low(q̇), τ_high(q̇))      (duet::TorqueSpeedCurve, core/include/duet/actuator.hpp)
//
// re-evaluated at the measured q̇ before every MuJoCo substep (the command is held between control
// samples, the saturation is not). τ_max is the actuator's ctrlrange (the URDF effort), q̇_max and the
// knee c come from the actuator's user data [q̇_max, c] (the generator writes them from the URDF velocity).
//
// Model and data: mjModel is read-only after load; mjData holds the state. Joint lists are resolved to
// MuJoCo addresses once (JointSet) so that the per-cycle calls (set_torques, step, read_*) allocate
// nothing. Set-up problems throw InputError; step() never throws for physics trouble, it returns a
// StepStatus, and after a divergence the plant refuses to step until its state is set again.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "duet/actuator.hpp"
#include "duet/sim/scene_data.hpp"
#include "duet/types.hpp"

namespace duet::sim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// MuJoCo's model from an MJCF (or URDF) file. Throws InputError "<path>: <MuJoCo's message>" on failure.
ModelPtr load_model(const std::string& path);

// A list of 1-DoF joints resolved to MuJoCo addresses (by name, in the order given).
struct JointSet {
  std::vector<std::string> names;
  std::vector<int> qpos_adr;  // into qpos
  std::vector<int> dof_adr;   // into qvel / qacc / qfrc_*
  std::vector<int> actuator;  // the joint's motor (index into ctrl), -1 when the joint has none
  int size() const { return static_cast<int>(names.size()); }
};

enum class StepCode {
  ok,
  overflow,  // contact or constraint buffer full: MuJoCo dropped constraints (mjWARN_CONTACTFULL/CNSTRFULL)
  diverged,  // bad qpos / qvel / qacc / ctrl: MuJoCo reset the state or zeroed the controls
};

struct StepStatus {
  StepCode code = StepCode::ok;
  int warning = -1;      // the mjtWarning that ended the step, -1 when ok
  int substep = 0;       // substeps completed before it
  double time = 0.0;     // simulated time when it happened
  bool ok() const { return code == StepCode::ok; }
};
// "diverged at t = 1.234 s: MuJoCo mjWARN_BADQACC (bad qacc: state reset)"
std::string describe(const StepStatus& status);

class Plant {
 public:
  // Loads the scene: installs the MuJoCo handlers, compiles the model, maps the actuated joints (one
  // motor per joint, gear 1), the hand sites r_ee / l_ee and the free base body. Resets to the "home"
  // keyframe when the model has one. Throws InputError naming `path`.
  static Plant load(const std::string& path);

  Plant(Plant&&) noexcept = default;
  Plant& operator=(Plant&&) noexcept = default;

  const mjModel& model() const { return *model_; }
  const mjData& data() const { return *data_; }
  mjData& mutable_data() { return *data_; }  // for scene objects and tests; call forward() after edits
  mjModel& mutable_model() { return *model_; }  // for scene objects (eq_active, tendon springs, friction)

  // --- joints ------------------------------------------------------------------------------------
  // The actuated joints, in actuator order (34 for duet).
  const JointSet& actuated() const { return actuated_; }
  // Resolves `names` (1-DoF joints). Throws InputError for an unknown or multi-DoF joint.
  JointSet joints(const std::vector<std::string>& names) const;
  // The T-N curve of actuated joint i (actuator order).
  const TorqueSpeedCurve& curve(int i) const { return curves_[static_cast<size_t>(i)]; }

  // --- commands ----------------------------------------------------------------------------------
  // Commanded torques for `set` (same order), held until changed. Joints without a motor are ignored.
  // A size mismatch is a programming error: std::invalid_argument.
  void set_torques(const JointSet& set, const Eigen::Ref<const VectorXd>& tau);
  // Commanded torques of all actuated joints (actuator order).
  void set_torques(const Eigen::Ref<const VectorXd>& tau);
  // What the actuators applied during the last substep (after the T-N curve), actuator order.
  const VectorXd& applied_torques() const { return tau_applied_; }
  const VectorXd& commanded_torques() const { return tau_cmd_; }

  // --- stepping ----------------------------------------------------------------------------------
  // n MuJoCo steps of timestep() each with the T-N curve applied before each; checks MuJoCo's
  // warning counters after every one. Stops at the first problem and returns it.
  StepStatus step(int n_substeps = 1);
  double time() const { return data_->time; }
  double timestep() const { return model_->opt.timestep; }
  // The physics step h (s): the model file's until set. A run sets h = Δt / substeps, so that one
  // control period of the plant is one control period of the controller. Throws InputError unless
  // 0 < h <= 0.1 s (MuJoCo clamps the soft constraints' time constants to 2h).
  void set_timestep(double h);

  // --- state -------------------------------------------------------------------------------------
  void read_q(const JointSet& set, Eigen::Ref<VectorXd> q) const;
  void read_qd(const JointSet& set, Eigen::Ref<VectorXd> qd) const;
  // X_WB: the pose of base_link in the world.
  Isometry3d base_pose() const;
  // [v; ω] of base_link's origin, in W.
  Vector6d base_velocity() const;
  // X_WH and X_BH of the hand frame (site r_ee / l_ee).
  Isometry3d hand_pose_world(Hand hand) const;
  Isometry3d hand_pose_base(Hand hand) const;
  int site_id(Hand hand) const { return hand == Hand::right ? site_r_ee_ : site_l_ee_; }

  // The robot's self-contacts after the last step: MuJoCo's contacts between two self-contact geoms
  // (named <link>_self<k>, colliding through the model's explicit <pair>s; docs/self_collision.md).
  int self_contacts() const;
  // Self-contacts on (the model's explicit pairs, all of them self-contact pairs) or off (no pair is
  // checked: the plant as it was without them, byte for byte). Throws InputError when switching off
  // a model whose explicit pairs are not all self-contact pairs.
  void set_self_contacts(bool on);

  // Sets q and q̇ of `set` (others unchanged), then recomputes the derived quantities (mj_forward).
  void set_joint_state(const JointSet& set, const Eigen::Ref<const VectorXd>& q, const Eigen::Ref<const VectorXd>& qd);
  // Sets the free base (pose X_WB, zero velocity), then mj_forward.
  void set_base_pose(const Isometry3d& X_WB);
  // Resets to the model's "home" keyframe (or qpos0 when it has none), zero torques, clears warnings.
  void reset_home();
  // mj_forward after external edits of mutable_data(); clears a divergence.
  void forward();

 private:
  Plant(ModelPtr model, DataPtr data);
  void apply_curve();
  void clear_warnings();

  ModelPtr model_;
  DataPtr data_;
  JointSet actuated_;
  std::vector<int> joint_actuator_;  // per MuJoCo joint: its motor, -1 if none
  std::vector<TorqueSpeedCurve> curves_;
  VectorXd tau_cmd_;
  VectorXd tau_applied_;
  int base_body_ = -1;
  int base_qpos_ = -1;
  int base_dof_ = -1;
  int site_r_ee_ = -1;
  int site_l_ee_ = -1;
  int home_key_ = -1;
  std::vector<char> self_geom_;  // per geom: a self-contact geom
  int npair_ = 0;                // the model's explicit pairs
  int diverged_warning_ = -1;  // the mjtWarning of a divergence, until the state is set again
  std::string path_;
};

}  // namespace duet::sim
