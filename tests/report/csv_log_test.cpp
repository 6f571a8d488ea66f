// The log's writer thread: every row reaches the file, in order, across block boundaries, each cell
// as printf formats it (%.9g, %d: a second implementation); flush() puts everything on disk while
// the log stays open; a full disk is reported, not hung on.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "csv_log.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string printf_row(const std::vector<double>& x, int k) {
  std::string row;
  char cell[64];
  for (std::size_t c = 0; c < x.size(); ++c) {
    std::snprintf(cell, sizeof cell, "%.9g", x[c]);
    row += cell;
    row += ',';
  }
  std::snprintf(cell, sizeof cell, "%d", k);
  return row + cell;
}

fs::path scratch(const char* name) {
  return fs::temp_directory_path() / (std::string(name) + std::to_string(::getpid()) + ".csv");
}

TEST(CsvLog, EveryRowReachesTheFileInOrderFormattedAsPrintfWould) {
  const fs::path file = scratch("duet_csv_log_rows_");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-320, 300);
  const double specials[] = {0.0, -0.0, 1.0, -1.0, 1e9, 123456789.0, 0.1, 1e-5, 5e-324,
                             std::numeric_limits<double>::max(), std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  const int rows = 3 * CsvLog::kRowsPerBlock * CsvLog::kBlocks + 17;  // wraps the ring, ends mid-block
  const int doubles = 5;
  std::vector<std::string> expected;
  {
    CsvLog log;
    log.open(file.string(), {"a", "b", "c", "d", "e", "k"});
    std::vector<double> x(doubles);
    for (int k = 0; k < rows; ++k) {
      for (int c = 0; c < doubles; ++c)
        x[static_cast<std::size_t>(c)] = c == 0 ? specials[k % std::size(specials)]
                                                : mantissa(rng) * std::pow(10.0, exponent(rng));
      for (double v : x) log.value(v);
      log.value(k - rows / 2);
      ASSERT_TRUE(log.end_row());
      expected.push_back(printf_row(x, k - rows / 2));
    }
  }  // closed by its destructor
  const std::vector<std::string> lines = lines_of(file);
  ASSERT_EQ(lines.size(), expected.size() + 1);
  EXPECT_EQ(lines[0], "a,b,c,d,e,k");
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(lines[i + 1], expected[i]) << "row " << i;
  fs::remove(file);
}

TEST(CsvLog, FlushPutsEveryRowOnDiskWhileTheLogStaysOpen) {
  const fs::path file = scratch("duet_csv_log_flush_");
  CsvLog log;
  log.open(file.string(), {"t"});
  for (int n : {1, CsvLog::kRowsPerBlock - 1, 2 * CsvLog::kRowsPerBlock}) {
    const std::size_t before = lines_of(file).size();
    for (int k = 0; k < n; ++k) {
      log.value(0.5 * k);
      ASSERT_TRUE(log.end_row());
    }
    ASSERT_TRUE(log.flush());
    EXPECT_EQ(lines_of(file).size(), before + static_cast<std::size_t>(n) + (before == 0 ? 1 : 0));
  }
  log.close();
  EXPECT_FALSE(log.is_open());
  EXPECT_FALSE(log.flush());
  fs::remove(file);
}

TEST(CsvLog, AFullDiskIsReportedByTheNextRowOrFlush) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  CsvLog log;
  log.open("/dev/full", {"t", "x"});
  bool reported = false;
  // the stdio buffer (1 MiB) fills, the writer's fwrite fails; rows go on being accepted until then
  for (int k = 0; k < 200000 && !reported; ++k) {
    log.value(1.0 / 3.0 + k);
    log.value(k);
    reported = !log.end_row();
  }
  if (!reported) reported = !log.flush();
  EXPECT_TRUE(reported);
  EXPECT_TRUE(log.failed());
  EXPECT_FALSE(log.flush());
  log.close();  // does not hang
}

}  // namespace
}  // namespace duet::app
