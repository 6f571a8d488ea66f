// The figures an expect: line may name (summary_metrics(), checked by load_scenario, from the run
// metrics' figure table) are exactly the figures a run writes: a press run with an object, faults and
// the self-collision report has every one of them in its summary, and every figure in its summary is one of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>

#include "run.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

TEST(SummaryMetrics, EveryNameIsInARunsSummary) {
  const Scenario s = load_scenario(DUET_SOURCE_DIR "/scenarios/e2_press_constrained.yaml",
                                   {"faults.push={hand: right, force: [0, 0, 2], start: 5, duration: 0.1}",
                                    "faults.latency=1", "report.self_collision=true"});
  RunOptions opt;
  opt.out_dir = (fs::temp_directory_path() / "duet_summary_metrics").string();
  opt.quiet = true;
  fs::remove_all(opt.out_dir);
  const RunResult r = run_scenario(s, opt);
  ASSERT_LE(r.exit_code, 1) << r.summary.dump(2);
  for (const std::string& name : summary_metrics()) EXPECT_NE(find_figure(r.summary, name), nullptr) << name;
  // and the other way round: every number, boolean or list of numbers the run wrote is a name an
  // expect: line may use, but for the run's own outcome and the per-joint, per-push and render details
  const std::vector<std::string> not_figures{"verdict", "pass", "exit_code", "render",
                                             "stabilizer.saturated_cycles_by_joint", "faults.pushes"};
  const auto listed = [](const std::string& name) {
    return std::find(summary_metrics().begin(), summary_metrics().end(), name) != summary_metrics().end();
  };
  int leaves = 0;
  std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& j,
                                                                          const std::string& path) {
    if (std::find(not_figures.begin(), not_figures.end(), path) != not_figures.end()) return;
    if (j.is_object()) {
      for (const auto& [key, value] : j.items()) walk(value, path.empty() ? key : path + "." + key);
      return;
    }
    const bool numbers = j.is_array() && !j.empty() && std::all_of(j.begin(), j.end(), [](const auto& x) { return x.is_number(); });
    if (j.is_number() || j.is_boolean() || numbers) {
      ++leaves;
      EXPECT_TRUE(listed(path)) << path << " is written but not in summary_metrics()";
    }
  };
  walk(r.summary, "");
  EXPECT_GT(leaves, 40);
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
