#pragma once
// Acceleration-level QP inverse kinematics with bimanual inequality constraints (the paper's
// Fig. 3(b), Sections II and IV; SPEC §2). One call of step() is one control cycle:
//
//   given the reference state (q_ref, q̇_ref, q̈_ref,pre) — the IK is open-loop on it — and the
//   desired hand poses x_des, ẋ_des:
//
//   ẍ_cmd = K (x_des − x_ref,pre) + D (ẋ_des − ẋ_ref,pre)        (26)/(28), per hand, 6-D in W:
//            pose error [p_des − p_ref; log(R_des R_refᵀ)]
//   x_des,secondary = x_des,primary ∘ T  when bimanual is on      (27), T from d*_spring
//   d*_spring = d* + f ⊘ k, f engaged over spring_ramp seconds     (23), duet: SpringRamp
//
//   minimize over q̈ ∈ Rⁿ   ‖J q̈ + J̇q̇ − ẍ_cmd,bi‖²_W1             (29), J = [J_A; J_B] 12×n
//                          + ‖q̈ − q̈_ref,pre‖²_W2                  (30)
//                          + ‖q̈ − q̈_posture‖²_W3                  (duet: null-space posture, W3 = 0 off)
//   subject to  the constraint blocks (constraint_block.hpp, blocks.hpp), rows in this order:
//               d-band damper (+ look-ahead) on G(X − Y) q̈       (21)-(25), `constrained` mode only
//               τ_low(q̇) − h ≤ M q̈ ≤ τ_high(q̇) − h               (34)-(35)
//               the blocks handed to the constructor, in their order
//               and joint limits (32)-(33) (+ look-ahead)         as simple bounds on q̈
//
//   if infeasible: the same QP with slack s on the rows of the relaxable blocks (the bimanual
//   band), ρ‖s‖² added (least violation); if that is infeasible too, once more with slack on the
//   relax-last blocks' rows as well (T-N); if that fails, or no relaxable block is active: hold,
//   q̈ = −hold_damping q̇_ref. The cycle never throws and never emits NaN.
//
//   the other methods (Mode; docs/comparison.md) change only how q̈ is found:
//     task (`weighted`)  rows 0-5 free; + ‖G(X − Y) q̈ − b_rel‖²_Wrel in (31) when W_relative > 0
//     velocity_box       rows 0-5 the velocity box −λ(d − d_low) ≤ ḋ⁺ ≤ λ(d_high − d) (constraints.hpp)
//     hierarchical       level 1: min ‖G(X − Y) q̈ − b_rel‖² + ε‖q̈ − q̈_ref,pre‖² under the other blocks;
//                        level 2: (31) with rows 0-5 G(X − Y) q̈ = G(X − Y) q̈₁* ± tolerance (relaxable)
//     nullspace          no QP: the task-priority closed form and saturation (nullspace.hpp) on the
//                        blocks' T-N rows and joint-limit bounds
//   b_rel = d̈_cmd − drift, d̈_cmd = K ⊙ (d*_spring − d) − D ⊙ ḋ (relative_task_target)
//
//   integrate: q̇_ref += q̈Δt;  q_ref += q̇_ref,old Δt + ½q̈Δt²
//
// The cycle allocates nothing once constructed (test CycleDoesNotAllocate).

#include <chrono>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "duet/ik/blocks.hpp"
#include "duet/ik/constraint_block.hpp"
#include "duet/ik/nullspace.hpp"
#include "duet/ik/relative_pose.hpp"
#include "duet/ik/spring_ramp.hpp"
#include "duet/qp.hpp"
#include "duet/robot_model.hpp"
#include "duet/types.hpp"

namespace duet::ik {

inline constexpr double kDeg2 = 2.0 * std::numbers::pi / 180.0;  // Table II: Δd_o = 2°

// The bimanual formulation (`ik.method`; docs/comparison.md). Every one is at the acceleration
// level and feeds the same integrator, stabilizer and plant.
enum class Mode {
  Task,          // `weighted`: no relative-pose rows; the objective alone keeps the relative pose
  Constrained,   // the paper's band rows (21)-(22), damper and look-ahead
  Nullspace,     // classical task priority: relative pose first, primary hand in its null space,
                 // damped least squares; limits by saturation (nullspace.hpp), no QP
  VelocityBox,   // the relative pose as a velocity box −λ(d − d_low) ≤ ḋ ≤ λ(d_high − d) on rows 0-5
  Hierarchical,  // two-level lexicographic QP: relative-pose equality task, then the objective (31)
};
enum class DriftMethod {
  Analytic,   // (Ẋ − Ẏ)q̇ from the hands' classical biases
  Numerical,  // central difference along q̇ (the paper's way), two more kinematics passes
};
std::string_view to_string(Mode m);  // task, constrained, nullspace, velocity_box, hierarchical
std::string_view method_name(Mode m);  // as to_string, with `weighted` for Mode::Task

struct IKSettings {
  double dt = 1e-3;  // s
  Mode mode = Mode::Constrained;
  bool bimanual = true;  // secondary target = primary ∘ T (27); off: each hand has its own target
  std::string frame_primary = "r_ee", frame_secondary = "l_ee";

  // PD task law (26)/(28), per hand [position; orientation]; not published: docs/controller.md
  Vector6d K = (Vector6d() << 400, 400, 400, 400, 400, 400).finished();  // 1/s²
  Vector6d D = (Vector6d() << 40, 40, 40, 40, 40, 40).finished();        // 1/s
  // task weights W1 (29) per hand and axis, W2 (30) per joint (scalar for all)
  Vector6d W1_primary = (Vector6d() << 1, 1, 1, 0.1, 0.1, 0.1).finished();
  Vector6d W1_secondary = (Vector6d() << 1, 1, 1, 0.1, 0.1, 0.1).finished();
  double W2 = 1e-4;
  // null-space posture (duet's addition, 0 = the paper literally): q̈_posture = Kp(q_home − q) − Kd q̇;
  // at 1e-4 the arms drifted to their limits on E1's 0.45 m family (docs/fidelity.md)
  double W3 = 1e-3, posture_kp = 25.0, posture_kd = 10.0;
  // the relative pose as a weighted task in the objective of the QP methods (0 = the paper):
  // ‖rows q̈ + drift − d̈_cmd‖²_Wrel, d̈_cmd = K ⊙ (d*_spring − d) − D ⊙ ḋ (relative_task_target)
  Vector6d W_relative = Vector6d::Zero();

  // bimanual constraint (3)-(6), (21)-(25); Table II
  double omega_n = 20.0, xi = 1.0;
  Vector6d delta_d = (Vector6d() << 0.015, 0.015, 0.015, kDeg2, kDeg2, kDeg2).finished();
  Vector6d spring_f = Vector6d::Zero();           // N, N·m
  Vector6d spring_k = Vector6d::Constant(1e3);    // N/m, N·m/rad; > 0
  // s, >= 0: when f changes, or the spring engages (constrained mode or bimanual switched on from
  // neither), the f of (23) moves from its value then (0 on engaging) to the new one along a
  // min-jerk blend over this time (spring_ramp.hpp); 0 = the paper's step
  double spring_ramp = 0.0;
  // the fixed relative transform T = X_AB* (d*_p = its translation, R* its rotation); when empty
  // reset() captures the relative pose of q0
  std::optional<Isometry3d> relative_target;
  bool exact_orientation_map = true;  // rows diag(I, J_l⁻¹R*ᵀ)(X − Y); false: (19)'s small-angle form
  DriftMethod drift = DriftMethod::Analytic;
  bool lookahead = true;              // discrete-time rows (docs/controller.md)
  Vector6d band_margin = Vector6d::Constant(1e-5);  // [NUMERIC] m, rad: 20x the observed O(Δt³) error

  // velocity_box: λ (1/s) of −λ(d − d_low) ≤ ḋ ≤ λ(d_high − d), λΔt ≤ 1
  double velocity_box_gain = 20.0;
  // nullspace: damped least squares, λ² = λ_max²(1 − (σ_min/ε)²) when σ_min < ε, else 0
  double dls_damping = 0.05, dls_threshold = 0.05;  // λ_max, ε [NUMERIC]
  bool clamping_loop = true;  // joint limits: the clamping loop (nullspace.hpp); false: clamp once, after
  // hierarchical: level 2 keeps rows q̈ within ± this of level 1's optimum (m/s², rad/s²) [NUMERIC]
  double hierarchy_tolerance = 1e-6;
  double hierarchy_regularization = 1e-6;  // level 1: + this ‖q̈ − q̈_ref,pre‖² (H positive definite)

  // joint limits (32)-(33)
  double joint_omega_n = 20.0, joint_xi = 1.0;
  // |q̈| cap (rad/s²): keeps d̈ nearly constant over a step (docs/controller.md); ∞ = off
  double qdd_max = std::numeric_limits<double>::infinity();
  // |q̇_ref + q̈Δt| ≤ (1 − tn_headroom) q̇_max in the simple bounds: the reference never outruns the
  // actuators' T-N curve, which only brakes beyond q̇_max (docs/controller.md, "Joint speed")
  bool joint_speed_limits = true;
  // rad: the reference keeps this far inside every joint limit, so that the plant, which follows it
  // within the stabilizer's tracking error, stays inside too (0 = the limits of (32)-(33) as given)
  double joint_limit_margin = 0.0;
  // T-N (34)-(35)
  bool torque_speed = true;
  bool torque_include_h = true;  // false: the paper's literal I q̈
  double tn_knee = 0.5;          // c of the T-N curve, every joint
  // the QP plans on the T-N curve shrunk to (1 − h) τ_max, (1 − h) q̇_max; the stabilizer's feedback
  // keeps the rest (docs/controller.md, "Torque headroom"); 0 = the paper's curve
  double tn_headroom = 0.0;

  // self-collision rows (self_collision.hpp; docs/self_collision.md): the damper (5)-(6) on each
  // pair's distance d_ij closer than influence_distance, keeping d_ij ≥ safety_distance; the block
  // is present only when the IK is given one (the run: when enabled at set-up)
  struct SelfCollision {
    bool enabled = false;
    double safety_distance = 0.02;    // d_s, m
    double influence_distance = 0.06; // d_i, m, > d_s
    double omega_n = 20.0, xi = 1.0;  // rad/s, 1
  } self_collision;

  // balance rows (balance.hpp; docs/controller.md "Balance"): the centre of pressure of the wrench
  // the ground must give the base, for the reference's q̈, kept `margin` inside the support polygon;
  // the block is present only when the IK is given one (the run: when enabled at set-up)
  struct Balance {
    bool enabled = false;
    double margin = 0.0;  // m, >= 0
    // the support polygon's four vertices (x, y) in W's z = 0 plane (the floor), counter-clockwise,
    // convex; duet's base: front caster, left wheel's outer edge, rear caster, right wheel's
    Eigen::Matrix<double, 2, 4> support = (Eigen::Matrix<double, 2, 4>() << 0.22, 0.0, -0.22, 0.0,  //
                                           0.0, 0.275, 0.0, -0.275).finished();
  } balance;

  // infeasibility
  double slack_weight = 1e6;   // ρ: [NUMERIC] large against W1 ~ 1, small enough for the Cholesky
  double hold_damping = 20.0;  // 1/s
  qp::Settings qp;
};

// Desired poses of both hands (Fig. 3(a)); the secondary's are ignored when bimanual is on.
struct HandTargets {
  Isometry3d X_des_primary = Isometry3d::Identity();
  Vector6d V_des_primary = Vector6d::Zero();  // [v; ω] in W
  Isometry3d X_des_secondary = Isometry3d::Identity();
  Vector6d V_des_secondary = Vector6d::Zero();
};

enum class CycleOutcome {
  Solved,   // the QP was optimal
  Relaxed,  // infeasible; the slack QP was optimal (relaxable rows violated by at most max_slack)
  Held,     // both failed: q̈ = −hold_damping q̇_ref
};
std::string_view to_string(CycleOutcome o);

struct CycleReport {
  CycleOutcome outcome = CycleOutcome::Solved;
  qp::Status status = qp::Status::Invalid;          // of the first QP
  qp::Status relaxed_status = qp::Status::Invalid;  // of the slack QP when it ran
  int iterations = 0;      // total over the solves of this cycle
  int active_rows = 0;     // of the QP that gave q̈
  int active_bounds = 0;
  double max_slack = 0.0;  // ‖s‖∞ of the slack QP
  // the band's share of s in a relaxed cycle, per axis [x y z rx ry rz]: how far each row of
  // (21)-(22) was moved (m/s², rad/s² of d̈; > 0: the row's lower side, < 0: its upper); 0 otherwise
  Vector6d band_slack = Vector6d::Zero();
  // the T-N rows' share: the largest |s| (N·m of M q̈) and its joint (−1: T-N not moved)
  double torque_slack = 0.0;
  int torque_slack_joint = -1;
  qp::Status level1_status = qp::Status::Invalid;  // hierarchical: of its level-1 QP
  int lookahead_conflicts = 0;
  double solve_time_us = 0.0;  // the QP solve(s), steady_clock
  double cycle_time_us = 0.0;  // the whole step()
  // the reference relative pose and its band at the start of the cycle (FK of q_ref)
  Vector6d d = Vector6d::Zero(), d_low = Vector6d::Zero(), d_high = Vector6d::Zero();
  Vector6d margin = Vector6d::Zero();  // min(d − d_low, d_high − d), negative outside
  // the self-collision block's (zero when it did not run): rows given, pairs inside d_i left without
  // a row, the closest proxy distance at the reference (m) and its pair
  int self_collision_rows = 0, self_collision_unrowed = 0;
  double self_collision_min_distance = 0.0;
  int self_collision_pair = -1;
};

class BimanualIK {
 public:
  // Throws InputError for unknown frames or inconsistent settings. `model` must outlive the IK.
  // `blocks`: constraint blocks beyond the built-in ones, their rows after the T-N rows (bound
  // blocks after the joint limits' bounds), in this order.
  BimanualIK(const RobotModel& model, const IKSettings& settings, ConstraintBlocks blocks = {});

  // Reference = q0 at rest; q0 is also the posture of the null-space task. Captures T when the
  // settings give none.
  void reset(const Eigen::Ref<const VectorXd>& q0);
  // Between cycles; the reference state is kept (no jump). Throws InputError for bad values.
  void set_settings(const IKSettings& settings);
  const IKSettings& settings() const { return settings_; }
  void set_mode(Mode m);
  void set_bimanual(bool on);
  void set_tolerance(const Vector6d& delta_d);
  void set_spring(const Vector6d& f, const Vector6d& k);
  void set_relative_target(const Isometry3d& T_AB);
  void capture_relative_target();  // T = the current reference relative pose

  // One control cycle. Never throws; allocates nothing.
  const CycleReport& step(const HandTargets& desired);
  // One cycle without a solve, e.g. while the sensors are blind: the reference decelerates,
  // q̈_ref = −hold_damping · q̇_ref (outcome Held). Never throws; allocates nothing.
  const CycleReport& hold();
  const CycleReport& report() const { return report_; }

  const VectorXd& q_ref() const { return q_ref_; }
  const VectorXd& qd_ref() const { return qd_ref_; }
  const VectorXd& qdd_ref() const { return qdd_ref_; }  // the last q̈ (q̈_ref,pre of the next cycle)
  // the reference relative pose of the current q_ref (updated by step() after integrating)
  const Vector6d& d() const { return d_; }
  Vector6d d_low() const { return band_->rows().d_low(); }
  Vector6d d_high() const { return band_->rows().d_high(); }
  Vector6d margin() const;
  // the f used in (23) this cycle (settings().spring_f is the commanded one) and its rate ḟ
  const Vector6d& spring_force() const { return spring_ramp_.value(); }
  const Vector6d& spring_force_rate() const { return spring_ramp_.rate(); }
  const Isometry3d& relative_target() const { return T_AB_; }
  Isometry3d relative_target_spring() const;  // T with the spring shift, the one (27) uses
  // hand poses of the current reference
  const Isometry3d& X_ref_primary() const { return X_ref_A_; }
  const Isometry3d& X_ref_secondary() const { return X_ref_B_; }
  // the secondary target the last cycle used
  const Isometry3d& X_des_secondary_used() const { return X_des_B_used_; }
  const qp::Problem& problem() const { return problem_; }  // the last QP (for --dump-qp)
  // the constraint blocks, built-in ones first, and their places in problem() (same order)
  const ConstraintBlocks& blocks() const { return blocks_; }
  const BlockLayout& layout() const { return layout_; }
  const RobotModel& model() const { return model_; }

 private:
  void validate(const IKSettings& s) const;
  void apply_settings();
  void update_relative_pose();  // FK of the reference → kin_, d_, X_ref_*
  void integrate();             // one step of q̈_ref: q_ref, q̇_ref, then update_relative_pose()
  CycleReport& begin_report();  // report_ with the cycle's start: d, band, margin; counters zeroed
  void build_objective(const HandTargets& desired);
  void build_constraints(CycleReport& r);  // every block into its slice; relaxable_active_
  // a least-violation QP (relaxed_ or relaxed_last_) from problem_, its slack columns' constant
  // parts left as the constructor set them
  const qp::Result& solve_relaxed(qp::Problem& relaxed, qp::Solver& solver, CycleReport& r);
  // the methods' solves (core/src/ik_methods.cpp); each leaves q̈ in qdd_ref_ and returns whether
  // it found one
  Vector6d relative_task() const;   // b_rel of the relative task, at the reference
  void add_relative_objective();    // W_relative's term into problem_
  bool solve_qp(CycleReport& r);    // problem_, then the least-violation QP
  bool solve_hierarchical(CycleReport& r);
  bool solve_nullspace(CycleReport& r);
  bool finite_qdd() const;
  // the spring acts in every method with a relative-pose task or rows (the band about d*_spring) or
  // with bimanual on ((27) via T)
  bool spring_engaged() const { return settings_.mode != Mode::Task || settings_.bimanual; }
  void update_spring(bool was_engaged);  // the ramp of f after a change of settings_
  void set_band_spring();                // the ramp's f, ḟ, f̈ → the band's rows

  const RobotModel& model_;
  IKSettings settings_;
  int n_;
  int frame_A_, frame_B_;
  RobotData data_;
  RelativePoseKinematics kin_;
  // the constraint blocks and their layout; band_ is blocks_[0], whose target the IK drives
  ConstraintBlocks blocks_;
  BimanualBand* band_ = nullptr;
  BlockLayout layout_;
  bool relaxable_active_ = false;  // this cycle
  bool relax_last_active_ = false;  // ... of them a relax-last block
  SpringRamp spring_ramp_;  // f of (23)
  Isometry3d T_AB_ = Isometry3d::Identity();
  bool have_T_ = false;

  // reference state
  VectorXd q_ref_, qd_ref_, qdd_ref_, q_home_;
  Vector6d d_ = Vector6d::Zero();
  Isometry3d X_ref_A_ = Isometry3d::Identity(), X_ref_B_ = Isometry3d::Identity();
  Isometry3d X_des_B_used_ = Isometry3d::Identity();

  // objective scratch
  Eigen::Matrix<double, 12, Eigen::Dynamic> J_;
  Eigen::Matrix<double, 12, Eigen::Dynamic> WJ_;
  Eigen::Matrix<double, 12, 1> rhs_, w1_;
  VectorXd qdd_posture_;

  // QPs: rows as layout_ places them; the relaxed ones have variables [q̈; s], s one per row of the
  // blocks relaxed first (relaxed_), or of every relaxable block (relaxed_last_)
  qp::Problem problem_, relaxed_, relaxed_last_;
  qp::Solver solver_, relaxed_solver_, relaxed_last_solver_;
  // hierarchical's level 1 (the relative task alone, rows 0-5 free) and nullspace's closed form
  qp::Problem level1_;
  qp::Solver level1_solver_;
  NullspaceHierarchy nullspace_;
  int tn_block_ = -1;  // the T-N block's index in blocks_ (its rows are nullspace's M q̈)
  CycleReport report_;
};

}  // namespace duet::ik
