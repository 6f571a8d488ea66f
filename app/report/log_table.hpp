#pragma once
// A run's log.csv read back for its report: the columns asked for, as numbers, and their min/max
// decimation for display (docs/reports.md).
//
// Decimation keeps the extremes: the log's time span is cut into `buckets` equal intervals (one per
// pixel column of a wide chart); each interval gives two rows, at its first and its last sample's
// time, holding every series' minimum and maximum over the interval in the order they occurred.
// A line through those rows covers exactly the pixels the full series would, so a peak of one
// cycle is still drawn at its height. An interval with one sample gives that sample; a log shorter
// than two rows per bucket is kept as it is.

#include <cstddef>
#include <string>
#include <vector>

namespace duet::app {

struct LogTable {
  std::vector<std::string> names;           // the columns read, in the order asked
  std::vector<std::vector<double>> values;  // values[c][row]; NaN where a cell is empty or not a number
  std::vector<std::string> header;          // every column of the file
  std::size_t rows = 0;

  // the column's index in `names`, or -1
  int find(const std::string& name) const;
};

// Reads the columns of `path` that `wanted` names (those the header lacks are left out of the
// table; `header` lists what the file has). A last line without its newline and short of cells
// (a run killed while writing it) is left out. Throws InputError naming the file and line for a
// missing file or another row with another number of cells than the header.
LogTable read_log(const std::string& path, const std::vector<std::string>& wanted);

// The header of `path` alone.
std::vector<std::string> read_log_header(const std::string& path);

struct Decimated {
  std::vector<double> t;                    // the rows' times
  std::vector<std::vector<double>> series;  // series[k][row]
};

// Min/max decimation of `series` (each the length of `t`, t non-decreasing) into at most
// 2 * buckets rows. NaN samples are skipped; a series with none in an interval gives NaN there.
Decimated decimate_min_max(const std::vector<double>& t, const std::vector<const std::vector<double>*>& series,
                           std::size_t buckets);

}  // namespace duet::app
