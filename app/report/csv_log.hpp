#pragma once
// A fast CSV writer for the per-cycle log: numbers are formatted with std::to_chars into a fixed
// line buffer and written through a large stdio buffer. No allocation per row. flush() is called at
// the end of a run and on interruption, so the log is complete up to the last finished cycle.
// The columns and what goes in them are the table of log_columns.hpp.

#include <cassert>
#include <charconv>
#include <cstdio>
#include <string>
#include <vector>

#include "duet/error.hpp"
#include "duet/types.hpp"

namespace duet::app {

class CsvLog {
 public:
  CsvLog() = default;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;
  ~CsvLog() { close(); }

  // Opens `path` and writes the header. Throws RuntimeFailure when the file cannot be written.
  void open(const std::string& path, const std::vector<std::string>& columns) {
    path_ = path;
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw RuntimeFailure("cannot write the log " + path);
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
    columns_ = static_cast<int>(columns.size());
    std::string header;
    for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
    header += "\n";
    write_raw(header.data(), header.size());
  }
  bool is_open() const { return file_ != nullptr; }

  // one row: call value() `columns` times, then end_row()
  void value(double x) {
    if (n_ + 32 > sizeof(line_)) return;  // cannot happen for the row widths duet writes
    if (cell_) line_[n_++] = ',';
    const auto r = std::to_chars(line_ + n_, line_ + sizeof(line_) - 2, x, std::chars_format::general, 9);
    n_ = static_cast<std::size_t>(r.ptr - line_);
    ++cell_;
  }
  void value(int x) {
    if (cell_) line_[n_++] = ',';
    const auto r = std::to_chars(line_ + n_, line_ + sizeof(line_) - 2, x);
    n_ = static_cast<std::size_t>(r.ptr - line_);
    ++cell_;
  }
  template <class Vec>
  void values(const Vec& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) value(static_cast<double>(v[i]));
  }
  // Ends the row. Returns false when the write failed (disk full, ...); the caller reports it.
  // A row has as many cells as the header (checked in debug builds).
  bool end_row() {
    assert(cell_ == columns_ && "a log row has other than the header's number of cells");
    line_[n_++] = '\n';
    const bool ok = write_raw(line_, n_);
    n_ = 0;
    cell_ = 0;
    return ok;
  }
  int columns() const { return columns_; }
  int cells() const { return cell_; }  // of the row being written
  bool flush() { return file_ && std::fflush(file_) == 0 && !failed_; }
  bool failed() const { return failed_; }
  void close() {
    if (file_) {
      std::fclose(file_);
      file_ = nullptr;
    }
  }

 private:
  bool write_raw(const char* p, std::size_t n) {
    if (!file_ || failed_) return false;
    if (std::fwrite(p, 1, n, file_) != n) failed_ = true;
    return !failed_;
  }
  std::FILE* file_ = nullptr;
  std::string path_;
  int columns_ = 0;
  char line_[8192];
  std::size_t n_ = 0;
  int cell_ = 0;
  bool failed_ = false;
};

}  // namespace duet::app
