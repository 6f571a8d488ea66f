// The closed loop's plant takes `substeps` physics steps of dt / substeps per control cycle, so the
// plant's clock (MuJoCo's own d->time) keeps the controller's: after k cycles both read k·dt, at any
// control period and any number of substeps (docs/fidelity.md). Before the plant's step followed
// the scenario, substeps = 10 ran ten model-file steps of 1 ms per 1 ms cycle.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "expect.hpp"
#include "phases.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

TEST(ClosedLoopPlantStep, ThePlantsClockKeepsTheControllersAtAnyStep) {
  for (const auto& [dt, substeps] : std::vector<std::pair<double, int>>{{1e-3, 1}, {1e-3, 10}, {5e-4, 4}, {2e-3, 3}}) {
    const Scenario s = load_scenario(DUET_SOURCE_DIR "/scenarios/e1_tracking_constrained.yaml",
                                     {"control.dt=" + std::to_string(dt), "control.substeps=" + std::to_string(substeps)});
    RobotSetup robot = RobotSetup::load(s.urdf, s.mjcf, s.home);
    ClosedLoop loop(s, robot);
    PhaseSequencer phases(s, loop);
    EXPECT_DOUBLE_EQ(robot.plant.timestep(), dt / substeps) << dt << " s, " << substeps << " substeps";
    const double t0 = robot.plant.time();
    ik::HandTargets targets;
    const int cycles = 50;
    for (std::int64_t k = 0; k < cycles; ++k) {
      const double t = static_cast<double>(k) * dt;
      phases.advance(t, loop);
      phases.desired(t, loop.ik(), targets);
      loop.step(k, targets, static_cast<int>(phases.index()), false);
      ASSERT_FALSE(loop.failed()) << loop.failure();
    }
    EXPECT_NEAR(robot.plant.time() - t0, cycles * dt, 1e-12) << dt << " s, " << substeps << " substeps";
  }
}

}  // namespace
}  // namespace duet::app
