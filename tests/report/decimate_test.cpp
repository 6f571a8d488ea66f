// The report's log reader and its min/max decimation (app/report/log_table.hpp), against a brute
// force over the same buckets.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "duet/error.hpp"
#include "html_page.hpp"
#include "log_table.hpp"

namespace duet::app {
namespace {

// the bucket of a time, as the decimation cuts the span
std::size_t bucket_of(double t, double t0, double span, std::size_t buckets) {
  const auto b = static_cast<std::size_t>(std::floor((t - t0) / span * static_cast<double>(buckets)));
  return std::min(b, buckets - 1);
}

TEST(Decimation, KeepsEveryBucketsMinimumAndMaximum) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::size_t n = 20011, buckets = 300;
  std::vector<double> t(n), a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 1e-3 * static_cast<double>(i + 1);
    a[i] = std::sin(t[i]) + 0.1 * noise(rng);
    b[i] = i == 12345 ? 50.0 : noise(rng);  // a one-sample spike
  }
  const Decimated d = decimate_min_max(t, {&a, &b}, buckets);
  ASSERT_LE(d.t.size(), 2 * buckets);
  ASSERT_EQ(d.series.size(), 2u);
  // brute force: per bucket, the min and max of each series; the decimated rows of that bucket
  // (by their time) hold exactly those two values
  const double t0 = t.front(), span = t.back() - t.front();
  for (const auto* y : {&a, &b}) {
    const std::size_t k = y == &a ? 0 : 1;
    std::vector<double> lo(buckets, INFINITY), hi(buckets, -INFINITY), dlo(buckets, INFINITY), dhi(buckets, -INFINITY);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = bucket_of(t[i], t0, span, buckets);
      lo[j] = std::min(lo[j], (*y)[i]);
      hi[j] = std::max(hi[j], (*y)[i]);
    }
    for (std::size_t r = 0; r < d.t.size(); ++r) {
      const std::size_t j = bucket_of(d.t[r], t0, span, buckets);
      dlo[j] = std::min(dlo[j], d.series[k][r]);
      dhi[j] = std::max(dhi[j], d.series[k][r]);
    }
    for (std::size_t j = 0; j < buckets; ++j) {
      EXPECT_EQ(dlo[j], lo[j]) << "bucket " << j;
      EXPECT_EQ(dhi[j], hi[j]) << "bucket " << j;
    }
  }
  EXPECT_EQ(*std::max_element(d.series[1].begin(), d.series[1].end()), 50.0);
  // the rows' times are samples' times, in order
  EXPECT_TRUE(std::is_sorted(d.t.begin(), d.t.end()));
  for (double x : d.t) EXPECT_TRUE(std::binary_search(t.begin(), t.end(), x));
}

TEST(Decimation, OrdersEachBucketsExtremesAsTheyOccurred) {
  // one bucket of 4 samples: max first, then min
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6, 7}, y{0, 9, -9, 0, 0, -5, 5, 0};
  const Decimated d = decimate_min_max(t, {&y}, 2);
  ASSERT_EQ(d.t, (std::vector<double>{0, 3, 4, 7}));
  EXPECT_EQ(d.series[0], (std::vector<double>{9, -9, -5, 5}));
}

TEST(Decimation, KeepsAShortLogAndSkipsNaN) {
  const std::vector<double> t{0, 1, 2}, y{1, NAN, 3};
  const Decimated whole = decimate_min_max(t, {&y}, 10);
  EXPECT_EQ(whole.t, t);
  const std::vector<double> t2{0, 1, 2, 3, 4, 5}, y2{NAN, NAN, 1, NAN, 2, 0};
  const Decimated d = decimate_min_max(t2, {&y2}, 2);
  ASSERT_EQ(d.series[0].size(), 4u);
  EXPECT_EQ(d.series[0][0], 1.0);
  EXPECT_EQ(d.series[0][1], 1.0);
  EXPECT_EQ(d.series[0][2], 2.0);  // max (t = 4) came before min (t = 5)
  EXPECT_EQ(d.series[0][3], 0.0);
}

TEST(LogTable, ReadsTheColumnsAskedAndNamesABadRow) {
  const auto dir = std::filesystem::temp_directory_path() / "duet_log_table_test";
  std::filesystem::create_directories(dir);
  const auto file = (dir / "log.csv").string();
  std::ofstream(file) << "t,a,b\n0.001,1,x\n0.002,2.5,3\n";
  const LogTable log = read_log(file, {"b", "t", "missing"});
  ASSERT_EQ(log.names, (std::vector<std::string>{"b", "t"}));
  EXPECT_EQ(log.rows, 2u);
  EXPECT_TRUE(std::isnan(log.values[0][0]));
  EXPECT_EQ(log.values[0][1], 3.0);
  EXPECT_EQ(log.values[1][1], 0.002);
  std::ofstream(file) << "t,a\n0.001,1\n0.002,4\n0.0";  // a run killed while writing its last row
  const LogTable cut = read_log(file, {"a", "t"});
  EXPECT_EQ(cut.rows, 2u);
  EXPECT_EQ(cut.values[0], (std::vector<double>{1, 4}));
  EXPECT_EQ(cut.values[1].size(), 2u);
  std::ofstream(file) << "t,a\n0.001,1\n0.002\n";
  try {
    read_log(file, {"t"});
    FAIL() << "a short row was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("log.csv:3"), std::string::npos) << e.what();
  }
}

TEST(HtmlPage, EscapesTextAndScriptData) {
  EXPECT_EQ(html::escape("a<b & \"c\"'"), "a&lt;b &amp; &quot;c&quot;&#39;");
  EXPECT_EQ(html::script_json("{\"x\":\"</script>\"}"), "{\"x\":\"<\\/script>\"}");
  EXPECT_EQ(html::number(NAN), "null");
  EXPECT_EQ(html::number_array({1.0, 0.123456789, INFINITY}), "[1,0.12346,null]");
}

}  // namespace
}  // namespace duet::app
