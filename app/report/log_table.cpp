#include "log_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "duet/error.hpp"

namespace duet::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> split_header(const std::string& line) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    names.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!names.empty() && !names.back().empty() && names.back().back() == '\r') names.back().pop_back();
  return names;
}

double parse_cell(const char* first, const char* last) {
  double x = kNaN;
  const auto r = std::from_chars(first, last, x);
  return r.ec == std::errc() && r.ptr == last ? x : kNaN;
}

}  // namespace

int LogTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> read_log_header(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) throw InputError(path, "", "cannot read the log (no header line)");
  return split_header(line);
}

LogTable read_log(const std::string& path, const std::vector<std::string>& wanted) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) throw InputError(path, "", "cannot read the log (no header line)");
  LogTable table;
  table.header = split_header(line);
  // slot[c] = index into table.values of the file's column c, or -1
  std::vector<int> slot(table.header.size(), -1);
  for (const std::string& w : wanted) {
    for (std::size_t c = 0; c < table.header.size(); ++c) {
      if (table.header[c] != w || slot[c] >= 0) continue;
      slot[c] = static_cast<int>(table.names.size());
      table.names.push_back(w);
      break;
    }
  }
  table.values.resize(table.names.size());
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const char* p = line.data();
    const char* end = p + line.size();
    if (end > p && end[-1] == '\r') --end;
    std::size_t c = 0;
    while (true) {
      const char* comma = p;
      while (comma < end && *comma != ',') ++comma;
      if (c < slot.size() && slot[c] >= 0) table.values[static_cast<std::size_t>(slot[c])].push_back(parse_cell(p, comma));
      ++c;
      if (comma == end) break;
      p = comma + 1;
    }
    // the last line of a log whose run was killed may be cut short: left out
    if (c < table.header.size() && in.eof()) {
      for (std::size_t k = 0; k < slot.size(); ++k)
        if (slot[k] >= 0 && k < c) table.values[static_cast<std::size_t>(slot[k])].pop_back();
      break;
    }
    if (c != table.header.size())
      throw InputError(path + ":" + std::to_string(line_no), "",
                       "a row of " + std::to_string(c) + " cells under a header of " +
                           std::to_string(table.header.size()));
    ++table.rows;
  }
  return table;
}

Decimated decimate_min_max(const std::vector<double>& t, const std::vector<const std::vector<double>*>& series,
                           std::size_t buckets) {
  Decimated out;
  out.series.resize(series.size());
  const std::size_t n = t.size();
  if (n == 0) return out;
  if (buckets == 0 || n <= 2 * buckets) {  // short enough to keep whole
    out.t = t;
    for (std::size_t k = 0; k < series.size(); ++k) out.series[k] = *series[k];
    return out;
  }
  const double t0 = t.front(), span = t.back() - t.front();
  std::size_t i = 0;
  for (std::size_t b = 0; b < buckets && i < n; ++b) {
    // the samples i .. j-1 whose time falls in bucket b (the last bucket takes the end)
    const double t_end = b + 1 == buckets ? std::numeric_limits<double>::infinity()
                                          : t0 + span * static_cast<double>(b + 1) / static_cast<double>(buckets);
    std::size_t j = i;
    while (j < n && t[j] < t_end) ++j;
    if (j == i) continue;
    const bool one = j - i == 1;
    out.t.push_back(t[i]);
    if (!one) out.t.push_back(t[j - 1]);
    for (std::size_t k = 0; k < series.size(); ++k) {
      const std::vector<double>& y = *series[k];
      std::size_t lo = n, hi = n;  // the indices of the minimum and the maximum
      for (std::size_t s = i; s < j; ++s) {
        if (std::isnan(y[s])) continue;
        if (lo == n || y[s] < y[lo]) lo = s;
        if (hi == n || y[s] > y[hi]) hi = s;
      }
      std::vector<double>& o = out.series[k];
      if (one) {
        o.push_back(y[i]);
      } else if (lo == n) {
        o.insert(o.end(), {kNaN, kNaN});
      } else {
        o.push_back(lo <= hi ? y[lo] : y[hi]);  // the extreme that came first, then the other
        o.push_back(lo <= hi ? y[hi] : y[lo]);
      }
    }
    i = j;
  }
  return out;
}

}  // namespace duet::app
