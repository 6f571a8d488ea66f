// A run's page from a hand-made run folder (app/report/html_report.hpp): the verdict rows, and the
// torques over the T-N curve at the logged joint speed against values worked out by hand.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "html_report.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// the page's data: the JSON inside <script id="duet-data">
json page_data(const std::string& html) {
  const std::string open = "<script id=\"duet-data\" type=\"application/json\">";
  const std::size_t a = html.find(open) + open.size(), b = html.find("</script>", a);
  return json::parse(html.substr(a, b - a));
}

TEST(RunPage, TorquesOverTheTorqueSpeedCurveAtTheLoggedSpeed) {
  const fs::path dir = fs::temp_directory_path() / "duet_run_page_test";
  fs::create_directories(dir);
  json summary{{"scenario", "hand_made"}, {"pass", false}, {"tolerance", {0.01, 0.01, 0.01, 1, 1, 1}},
               {"verdict", {{{"expect", "a < 1"}, {"where", "x.yaml:1:1"}, {"pass", true}, {"value", 0}, {"bound", {1}}},
                            {{"expect", "b < 1"}, {"where", "x.yaml:2:1"}, {"pass", false}, {"value", 2}, {"bound", {1}}}}}};
  std::ofstream(dir / "summary.json") << summary.dump();
  std::ofstream(dir / "scenario.yaml") << "name: hand_made\n";
  {
    std::ofstream log(dir / "log.csv");
    log << "t,phase,err_ref_x,err_ref_y,err_ref_z,err_ref_rx,err_ref_ry,err_ref_rz,tau_j,qd_j\n";
    // τ_max 10, q̇_max 2, knee 0.5: τ_high(1.5) = 10 (2 − 1.5) / (2 − 1) = 5, τ_low(1.5) = −10
    log << "0.001,0,0.005,0,0,0,0,0,4,1.5\n";
    log << "0.002,0,0,0,0,0,0,0,-4,1.5\n";
    log << "0.003,0,0,0,0,0,0,0,6,0.2\n";
  }
  RunReportOptions o;
  o.out = dir / "report.html";
  o.tau_max = {{"j", 10.0}};
  o.qd_max = {{"j", 2.0}};
  o.tn_knee = 0.5;
  const std::string html = run_report_html(dir, o);
  // one row per expect: line, with its verdict
  std::size_t rows = 0;
  for (std::size_t p = html.find("class=\"expect-row"); p != std::string::npos; p = html.find("class=\"expect-row", p + 1))
    ++rows;
  EXPECT_EQ(rows, 2u);
  EXPECT_NE(html.find("expect-row fail\" data-pass=\"false\"><td class=\"expect\"><code>b &lt; 1"), std::string::npos);
  const json data = page_data(html);
  ASSERT_EQ(data["rows"], 3);
  int found = 0;
  for (const json& c : data["charts"]) {
    if (c["id"] == "torque") {
      ++found;
      ASSERT_EQ(c["series"].size(), 1u);
      const json& v = data["series"][c["series"][0].get<std::size_t>()];
      EXPECT_DOUBLE_EQ(v[0].get<double>(), 0.8);   // 4 / τ_high(1.5)
      EXPECT_DOUBLE_EQ(v[1].get<double>(), -0.4);  // −4 / |τ_low(1.5)|
      EXPECT_DOUBLE_EQ(v[2].get<double>(), 0.6);   // 6 / τ_max below the knee
    }
    if (c["id"] == "band_reference") {
      ++found;
      EXPECT_DOUBLE_EQ(data["series"][c["series"][0].get<std::size_t>()][0].get<double>(), 0.5);  // 5 mm of 10
    }
  }
  EXPECT_EQ(found, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace duet::app
