// Constraint blocks registered from outside the IK: a toy block defined here takes the place the
// layout gives it, its row is in the problem there, and the solution obeys it (or, relaxable and
// infeasible, violates it by the reported slack).
#define EIGEN_RUNTIME_NO_MALLOC  // every TU of test_ik agrees on Eigen's allocation check
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "duet/error.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "ik_test_util.hpp"

namespace duet::ik {
namespace {

using test::duet_model;

// one row e_jᵀ q̈ ∈ [lower, upper]: bounds joint j's acceleration
class JointAccelerationRow final : public ConstraintBlock {
 public:
  JointAccelerationRow(int joint, double lower, double upper, bool relaxable)
      : joint_(joint), lower_(lower), upper_(upper), relaxable_(relaxable) {}
  std::string_view name() const override { return "joint_acceleration_row"; }
  int size() const override { return 1; }
  bool relaxable() const override { return relaxable_; }
  void compute(const CycleState&, BlockSlice out, CycleReport&) override {
    out.C().setZero();
    out.C()(0, joint_) = 1.0;
    out.lower()[0] = lower_;
    out.upper()[0] = upper_;
  }

 private:
  int joint_;
  double lower_, upper_;
  bool relaxable_;
};

// the right hand pulled 0.2 m sideways: the first cycle asks for large accelerations
HandTargets far_target(const BimanualIK& ik) {
  HandTargets h;
  h.X_des_primary = ik.X_ref_primary();
  h.X_des_primary.translation() += Vector3d(0.0, 0.2, 0.0);
  return h;
}

ConstraintBlocks one_block(int joint, double lower, double upper, bool relaxable) {
  ConstraintBlocks blocks;
  blocks.push_back(std::make_unique<JointAccelerationRow>(joint, lower, upper, relaxable));
  return blocks;
}

TEST(ConstraintBlocks, BlockRegisteredFromOutsideIsPlacedAfterBuiltInRowsAndObeyed) {
  const RobotModel& m = duet_model();
  const int n = m.nv(), joint = 7;  // the right elbow
  IKSettings settings;
  BimanualIK plain(m, settings);
  plain.reset(test::home_q());
  plain.step(far_target(plain));
  const double free_qdd = plain.qdd_ref()[joint];
  const double cap = 0.25 * std::abs(free_qdd);
  ASSERT_GT(cap, 1.0);  // the free solution moves the elbow hard: the cap will bind

  BimanualIK ik(m, settings, one_block(joint, -cap, cap, false));
  ik.reset(test::home_q());
  // the layout: bimanual 6 rows, T-N n rows, then the toy row; the joint limits' n bounds
  const BlockLayout& layout = ik.layout();
  ASSERT_EQ(layout.places().size(), 4u);
  EXPECT_EQ(ik.blocks()[3]->name(), "joint_acceleration_row");
  EXPECT_EQ(layout.places()[3].offset, 6 + n);
  EXPECT_EQ(layout.places()[2].kind, BlockKind::Bounds);
  EXPECT_EQ(layout.rows(), 7 + n);
  EXPECT_EQ(layout.bounds(), n);
  EXPECT_EQ(layout.slack_columns(), 6 + n);  // the band's and T-N's
  const CycleReport& r = ik.step(far_target(ik));
  const qp::Problem& p = ik.problem();
  ASSERT_EQ(p.m(), 7 + n);
  // the built-in rows and bounds are those of the IK without the block, bit for bit
  const qp::Problem& ref = plain.problem();
  EXPECT_TRUE(p.C.topRows(6 + n) == ref.C);
  EXPECT_TRUE(p.l.head(6 + n) == ref.l && p.u.head(6 + n) == ref.u);
  EXPECT_TRUE(p.lb == ref.lb && p.ub == ref.ub);
  // the toy row at its offset
  VectorXd e = VectorXd::Zero(n);
  e[joint] = 1.0;
  EXPECT_TRUE(p.C.row(6 + n).transpose() == e);
  EXPECT_EQ(p.l[6 + n], -cap);
  EXPECT_EQ(p.u[6 + n], cap);
  // obeyed, and binding: the elbow's q̈ at the cap on the side the free solution went
  EXPECT_EQ(r.outcome, CycleOutcome::Solved);
  EXPECT_NEAR(ik.qdd_ref()[joint], std::copysign(cap, free_qdd), 1e-9 * cap);
}

TEST(ConstraintBlocks, RelaxableBlockFromOutsideGetsItsSlackColumn) {
  // task mode (the band inactive): a relaxable row asking the elbow for more acceleration than its
  // joint-limit bound allows makes the QP infeasible; the least-violation QP keeps the bound (hard)
  // and violates the row by its slack, s = l − ub_j
  const RobotModel& m = duet_model();
  const int joint = 7;
  IKSettings settings;
  settings.mode = Mode::Task;
  BimanualIK ik(m, settings, one_block(joint, 1e4, qp::kInf, true));
  ik.reset(test::home_q());
  const int n = m.nv();
  EXPECT_EQ(ik.layout().places()[3].slack, 6);  // after the band's; T-N's, relaxed last, after it
  EXPECT_EQ(ik.layout().places()[1].slack, 7);
  EXPECT_EQ(ik.layout().slack_columns_first(), 7);
  EXPECT_EQ(ik.layout().slack_columns(), 7 + n);
  const CycleReport& r = ik.step(far_target(ik));
  const double ub = ik.problem().ub[joint];
  ASSERT_LT(ub, 1e3);
  EXPECT_EQ(r.status, qp::Status::Infeasible);
  EXPECT_EQ(r.outcome, CycleOutcome::Relaxed);
  EXPECT_NEAR(ik.qdd_ref()[joint], ub, 1e-9 * std::abs(ub) + 1e-9);
  EXPECT_NEAR(r.max_slack, 1e4 - ub, 1e-6 * 1e4);
}

// an inactive block (a toy row active in task mode only; the band outside `constrained` mode, T-N
// switched off) has its slice written free: zero rows, −∞..∞
class TaskModeRow final : public ConstraintBlock {
 public:
  std::string_view name() const override { return "task_mode_row"; }
  int size() const override { return 1; }
  bool active(const CycleState& state) const override { return state.settings.mode == Mode::Task; }
  void compute(const CycleState&, BlockSlice out, CycleReport&) override {
    out.C().setOnes();
    out.lower()[0] = -1.0;
    out.upper()[0] = 1.0;
  }
};

TEST(ConstraintBlocks, InactiveBlocksAreWrittenFree) {
  const RobotModel& m = duet_model();
  const int n = m.nv();
  IKSettings settings;
  settings.torque_speed = false;
  ConstraintBlocks blocks;
  blocks.push_back(std::make_unique<TaskModeRow>());
  BimanualIK ik(m, settings, std::move(blocks));
  ik.reset(test::home_q());
  auto is_free = [&](int first, int count) {
    const qp::Problem& p = ik.problem();
    return p.C.middleRows(first, count).isZero(0.0) && (p.l.segment(first, count).array() == -qp::kInf).all() &&
           (p.u.segment(first, count).array() == qp::kInf).all();
  };
  ik.step(far_target(ik));  // constrained: the band written, T-N and the toy row free
  EXPECT_FALSE(is_free(0, 6));
  EXPECT_TRUE(is_free(6, n));
  EXPECT_TRUE(is_free(6 + n, 1));
  ik.set_mode(Mode::Task);
  ik.step(far_target(ik));  // task: the band free, the toy row written
  EXPECT_TRUE(is_free(0, 6));
  EXPECT_TRUE(is_free(6, n));
  EXPECT_FALSE(is_free(6 + n, 1));
  EXPECT_EQ(ik.problem().l[6 + n], -1.0);
}

TEST(ConstraintBlocks, BoundBlocksPastTheLastVariableAreRefused) {
  class TooManyBounds final : public ConstraintBlock {
   public:
    std::string_view name() const override { return "too_many_bounds"; }
    BlockKind kind() const override { return BlockKind::Bounds; }
    int size() const override { return 1; }
    void compute(const CycleState&, BlockSlice, CycleReport&) override {}
  };
  ConstraintBlocks blocks;
  blocks.push_back(std::make_unique<TooManyBounds>());  // the joint limits already bound all n
  EXPECT_THROW(BimanualIK(duet_model(), IKSettings{}, std::move(blocks)), InputError);
}

}  // namespace
}  // namespace duet::ik
