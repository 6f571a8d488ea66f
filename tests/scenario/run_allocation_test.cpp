// A run's cycle allocates nothing once sized: phase sequencer, closed loop (with the fault channel:
// noise, latency, drops, a push), run metrics and the log, over cycles after the first. Counted by
// the interposed allocator (tests/support/malloc_counter.hpp; not under the sanitizers).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "closed_loop.hpp"
#include "expect.hpp"
#include "log_columns.hpp"
#include "malloc_counter.hpp"
#include "phases.hpp"
#include "run_metrics.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;
using duet::test::g_allocations;
using duet::test::g_counting;

// cycles [20, last) of `s` allocate nothing (the first 20 enter the phase and size everything)
void expect_no_allocation(const Scenario& s, std::int64_t last) {
  RobotSetup robot = RobotSetup::load(s.urdf, s.mjcf, s.home);
  ClosedLoop loop(s, robot);
  PhaseSequencer phases(s, loop);
  MetricsSetup ms;
  ms.dt = s.ik.dt;
  ms.joint_names = robot.model.joint_names();
  ms.q_low = robot.model.q_low();
  ms.q_high = robot.model.q_high();
  if (const collision::CollisionModel* cm = loop.self_collision())
    for (int k = 0; k < static_cast<int>(cm->pairs().size()); ++k) ms.self_collision_pairs.push_back(cm->pair_name(k));
  RunMetrics metrics(ms, s.faults);
  const fs::path file = fs::temp_directory_path() / ("duet_run_allocation_" + std::to_string(::getpid()) + ".csv");
  RunLog log;
  log.open(file.string(), {robot.qp_joints, true, false, loop.self_collision() != nullptr});
  ik::HandTargets targets;
  const auto cycle = [&](std::int64_t k) {
    const double t = static_cast<double>(k) * s.ik.dt;
    phases.advance(t, loop);
    phases.desired(t, loop.ik(), targets);
    const CycleRecord& r = loop.step(k, targets, static_cast<int>(phases.index()), phases.phase().measure);
    metrics.add(r);
    return !loop.failed() && log.write(r);
  };
  for (std::int64_t k = 0; k < 20; ++k) ASSERT_TRUE(cycle(k));  // enters the phase, sizes everything
  // the counter sees an allocation of this binary
  g_allocations = 0;
  g_counting = true;
  auto* probe = new std::vector<int>(64);
  asm volatile("" : : "g"(probe) : "memory");
  delete probe;
  g_counting = false;
  ASSERT_GT(g_allocations.load(), 0);
  g_allocations = 0;
  g_counting = true;
  bool ok = true;
  for (std::int64_t k = 20; k < last; ++k) ok = cycle(k) && ok;
  g_counting = false;
  EXPECT_TRUE(ok);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(loop.record().t, 1e-3 * static_cast<double>(last - 20));
  log.close();
  fs::remove(file);
}

TEST(RunCycle, AllocatesNothingOnceSized) {
  if (!DUET_COUNT_MALLOC) GTEST_SKIP() << "the sanitizer owns malloc";
  const Scenario s = load_scenario(DUET_SOURCE_DIR "/scenarios/e1_tracking_constrained.yaml",
                                   {"faults.latency=2", "faults.drop_rate=0.05", "faults.noise.position=1e-4",
                                    "faults.push={hand: right, force: [0, 5, 0], start: 0.05, duration: 0.1}"});
  expect_no_allocation(s, 220);  // through the push (50-150 ms)
}

TEST(RunCycle, AllocatesNothingWithSelfCollisionRowsAndContacts) {
  // the rows, the monitor, the sc_* columns and the plant's self-contacts: e3 on from the start of
  // the pull-in (rows from the first cycle: the upper arms are within d_i of the chest at home),
  // e3 off through its first self-contacts
  if (!DUET_COUNT_MALLOC) GTEST_SKIP() << "the sanitizer owns malloc";
  expect_no_allocation(load_scenario(DUET_SOURCE_DIR "/scenarios/e3_self_collision_on.yaml", {}), 600);
  const Scenario off = load_scenario(DUET_SOURCE_DIR "/scenarios/e3_self_collision_off.yaml", {});
  expect_no_allocation(off, 2600);
}

}  // namespace
}  // namespace duet::app
