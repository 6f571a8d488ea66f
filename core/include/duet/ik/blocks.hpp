#pragma once
// The IK's built-in constraint blocks (constraint_block.hpp), each the QP's face of one of the row
// builders of constraints.hpp, in the order BimanualIK registers them:
//
//   BimanualBand      (21)-(25)  6 rows, `constrained` and `velocity_box` (its box replaces the
//                                damper's rows there), relaxable (the least-violation QP)
//   TorqueSpeedBlock  (34)-(35)  n rows, when IKSettings::torque_speed
//   JointLimitBlock   (32)-(33)  n simple bounds, always

#include "duet/ik/constraint_block.hpp"
#include "duet/ik/constraints.hpp"

namespace duet::ik {

// (21)-(25): the d-band damper on G(X − Y) q̈. The IK drives its target (d*, the spring's f and
// rates) through rows(); with DriftMethod::Numerical the drift of the rows' bounds is replaced by a
// central difference along q̇ (its own scratch kinematics). With Mode::VelocityBox the same six rows
// are the velocity box of VelocityBoxRows about the same band [d_low, d_high] instead.
class BimanualBand final : public ConstraintBlock {
 public:
  BimanualBand(const RobotModel& model, int frame_A, int frame_B);
  std::string_view name() const override { return "bimanual"; }
  int size() const override { return 6; }
  bool relaxable() const override { return true; }
  void configure(const IKSettings& s) override;
  bool active(const CycleState& state) const override;
  void compute(const CycleState& state, BlockSlice out, CycleReport& report) override;

  BimanualRows& rows() { return rows_; }
  const BimanualRows& rows() const { return rows_; }
  // R* of the scratch kinematics of the numerical drift (the IK's kinematics has the same)
  void set_R_star(const Matrix3d& R_star) { kin_scratch_.set_R_star(R_star); }

 private:
  BimanualRows rows_;
  VelocityBoxRows box_;
  RobotData scratch_;
  RelativePoseKinematics kin_scratch_;
  VectorXd q_scratch_;
};

// (34)-(35): τ_low(q̇) − h ≤ M q̈ ≤ τ_high(q̇) − h on the planning curve (the actuator's shrunk by
// IKSettings::tn_headroom), M and h at the reference state.
class TorqueSpeedBlock final : public ConstraintBlock {
 public:
  TorqueSpeedBlock(const RobotModel& model, const IKSettings& s);
  std::string_view name() const override { return "torque_speed"; }
  int size() const override { return model_.nv(); }
  // relaxable last: T-N and the joint-limit bounds (hard) can exclude each other (the damper braking
  // a joint harder than its torque allows), which no move of the band mends; then these rows move
  // too. Where moving the band suffices, the reference keeps within the torque the plant has.
  bool relaxable() const override { return true; }
  bool relax_last() const override { return true; }
  void configure(const IKSettings& s) override;
  bool active(const CycleState& state) const override;
  void compute(const CycleState& state, BlockSlice out, CycleReport& report) override;

 private:
  const RobotModel& model_;
  double knee_, headroom_;  // of the curve in rows_
  TorqueSpeedRows rows_;
};

// (32)-(33): the damper on q (with the look-ahead and the |q̈| cap) as the simple bounds of q̈.
class JointLimitBlock final : public ConstraintBlock {
 public:
  explicit JointLimitBlock(const RobotModel& model);
  std::string_view name() const override { return "joint_limits"; }
  BlockKind kind() const override { return BlockKind::Bounds; }
  int size() const override { return static_cast<int>(bounds_.lower().size()); }
  void configure(const IKSettings& s) override;
  void compute(const CycleState& state, BlockSlice out, CycleReport& report) override;

 private:
  JointLimitBounds bounds_;
  VectorXd qd_max_;  // the actuators' rated speed (URDF velocity)
};

// The built-in blocks in their row order, the band first (BimanualIK drives its target); a new
// built-in block is one line in this list (core/src/ik_blocks.cpp).
ConstraintBlocks builtin_blocks(const RobotModel& model, const IKSettings& s, int frame_A, int frame_B);

}  // namespace duet::ik
