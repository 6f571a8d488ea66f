// The figures an expect: line may name (summary_metrics(), checked by load_scenario) are exactly
// figures a run writes: a press run with an object and faults has every one of them in its summary.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "run.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

TEST(SummaryMetrics, EveryNameIsInARunsSummary) {
  const Scenario s = load_scenario(DUET_SOURCE_DIR "/scenarios/e2_press_constrained.yaml",
                                   {"faults.push={hand: right, force: [0, 0, 2], start: 5, duration: 0.1}",
                                    "faults.latency=1"});
  RunOptions opt;
  opt.out_dir = (fs::temp_directory_path() / "duet_summary_metrics").string();
  opt.quiet = true;
  fs::remove_all(opt.out_dir);
  const RunResult r = run_scenario(s, opt);
  ASSERT_LE(r.exit_code, 1) << r.summary.dump(2);
  for (const std::string& name : summary_metrics()) EXPECT_NE(find_figure(r.summary, name), nullptr) << name;
  // and the other way round, for the groups an expect: line uses most: nothing left out
  for (const char* group : {"qp", "faults", "joint_limits", "samples_outside_band"})
    for (const auto& [key, value] : r.summary[group].items())
      if (value.is_number()) {
        const std::string name = std::string(group) + "." + key;
        EXPECT_NE(std::find(summary_metrics().begin(), summary_metrics().end(), name), summary_metrics().end())
            << name << " is written but not in summary_metrics()";
      }
  fs::remove_all(opt.out_dir);
}

TEST(SummaryMetrics, AnUnknownNameIsRefusedWhenTheScenarioIsRead) {
  try {
    load_scenario(DUET_SOURCE_DIR "/scenarios/e1_tracking_constrained.yaml", {"expect.0=qp.held_cycle == 0"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no figure 'qp.held_cycle' in summary.json; under 'qp': "), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace duet::app
