#pragma once
// A constraint block: a group of the IK's QP rows `l ≤ C q̈ ≤ u`, or of its simple bounds
// `lb ≤ q̈ ≤ ub`, that one small class computes into its slice of a preallocated qp::Problem
// (TSID's tasks, mink's limits). The IK knows blocks only through this interface:
//
//   size()       rows, or bounds, fixed at construction; the layout (row and bound offsets, slack
//                columns) follows from the blocks present and their registration order
//   configure()  between cycles, when the settings change (may allocate)
//   active()     this cycle? an inactive block's slice is written free: zero rows, −∞..∞
//   compute()    its rows (or bounds) at the cycle's state, and its figures into the report;
//                allocates nothing
//   relaxable()  whether the least-violation QP may give its rows a slack column s (ρ‖s‖²)
//   relax_last() relaxable only in a second least-violation QP, when moving the other relaxable
//                rows alone leaves the problem infeasible (the others' slack columns stay free)
//
// A new block is one class (one new file) and one registration: handed to BimanualIK's constructor,
// or one line in builtin_blocks() (core/src/ik_blocks.cpp). The IK's cycle loops over the layout
// and names no block.

#include <memory>
#include <string_view>
#include <vector>

#include "duet/ik/relative_pose.hpp"
#include "duet/qp.hpp"
#include "duet/robot_model.hpp"
#include "duet/types.hpp"

namespace duet::ik {

struct IKSettings;   // bimanual_ik.hpp
struct CycleReport;  // bimanual_ik.hpp

// The state of one control cycle, as the blocks see it: the reference (q, q̇) = (q_ref, q̇_ref),
// `data` after forward_kinematics(q, q̇) (a block may run more algorithms on it, e.g. crba), and the
// relative-pose kinematics of the reference.
struct CycleState {
  const RobotModel& model;
  RobotData& data;
  const VectorXd& q;
  const VectorXd& qd;
  const RelativePoseKinematics& kin;
  const IKSettings& settings;
};

enum class BlockKind {
  Rows,    // rows of C with l, u
  Bounds,  // simple bounds lb, ub on a range of the variables
};

// A block's place in the problem: rows [offset, offset + size) of C, l, u, or the bounds of the
// variables [offset, offset + size); `slack` is its first slack column in the relaxed QP (counted
// from the first slack variable), −1 when its rows are not relaxed; `relax_last`: its columns come
// after every other block's, and only the second least-violation QP has them.
struct BlockPlace {
  BlockKind kind = BlockKind::Rows;
  int offset = 0, size = 0, slack = -1;
  bool relax_last = false;
};

// The slice of a problem a block writes. For a row block C() is its rows (all columns) and
// lower()/upper() its l, u; for a bound block lower()/upper() are its lb, ub.
class BlockSlice {
 public:
  BlockSlice(qp::Problem& p, const BlockPlace& place) : p_(p), place_(place) {}
  Eigen::Block<MatrixXd> C() { return p_.C.middleRows(place_.offset, place_.size); }
  Eigen::VectorBlock<VectorXd> lower() { return vec(place_.kind == BlockKind::Rows ? p_.l : p_.lb); }
  Eigen::VectorBlock<VectorXd> upper() { return vec(place_.kind == BlockKind::Rows ? p_.u : p_.ub); }
  int size() const { return place_.size; }
  // an inactive block: rows 0 with −∞..∞, or free bounds
  void set_free();

 private:
  Eigen::VectorBlock<VectorXd> vec(VectorXd& v) { return v.segment(place_.offset, place_.size); }
  qp::Problem& p_;
  const BlockPlace& place_;
};

class ConstraintBlock {
 public:
  virtual ~ConstraintBlock() = default;
  virtual std::string_view name() const = 0;
  virtual BlockKind kind() const { return BlockKind::Rows; }
  virtual int size() const = 0;
  virtual bool relaxable() const { return false; }
  virtual bool relax_last() const { return false; }  // only with relaxable()
  virtual void configure(const IKSettings& /*settings*/) {}
  virtual bool active(const CycleState& /*state*/) const { return true; }
  // Only for an active block. Never throws; allocates nothing.
  virtual void compute(const CycleState& state, BlockSlice out, CycleReport& report) = 0;
};

using ConstraintBlocks = std::vector<std::unique_ptr<ConstraintBlock>>;

// The row and bound offsets and the slack columns of a list of blocks, in their order: row blocks
// stacked from row 0, bound blocks from variable 0 (at most nv bounds in all; the variables no block
// bounds are free), one slack column per row of each relaxable block: the relax-last blocks' after
// the others'.
class BlockLayout {
 public:
  BlockLayout() = default;
  // Throws InputError when the bound blocks claim more than nv variables or a size is negative.
  BlockLayout(const ConstraintBlocks& blocks, int nv);
  const std::vector<BlockPlace>& places() const { return places_; }  // one per block, same order
  int rows() const { return rows_; }
  int bounds() const { return bounds_; }
  int slack_columns() const { return slack_; }
  int slack_columns_first() const { return slack_first_; }  // of the blocks not relaxed last

 private:
  std::vector<BlockPlace> places_;
  int rows_ = 0, bounds_ = 0, slack_ = 0, slack_first_ = 0;
};

}  // namespace duet::ik
