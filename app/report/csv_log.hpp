#pragma once
// The per-cycle log's CSV writer. The control cycle only copies its row's numbers into a block
// sized at open(); a writer thread formats full blocks (std::to_chars, 9 significant digits) and
// writes them through a large stdio buffer. Formatting E1's row of 97 numbers takes about 5.4 µs,
// as long as the IK's whole cycle (docs/fidelity.md, "The default step"), so the control thread
// does none of it and no I/O: the way a robot's 1 kHz loop logs. Nothing is allocated per row; the writer allocates nothing either.
//
// When the writer falls behind by every block, end_row() waits for one to come free: no row is
// dropped. flush() hands over the partial block and returns once everything is on disk (the end
// of a run, an interruption), so the log is complete up to the last finished row. A failed write
// (disk full, ...) is reported by the next end_row() or flush() after it. The writer blocks every
// signal: they reach the thread that runs the loop.
// The columns and what goes in them are the table of log_columns.hpp.

#include <array>
#include <atomic>
#include <cassert>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "duet/types.hpp"

namespace duet::app {

class CsvLog {
 public:
  static constexpr int kRowsPerBlock = 256;
  static constexpr int kBlocks = 8;  // one being filled, the others queued or being written

  CsvLog() = default;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;
  ~CsvLog() { close(); }

  // Opens `path`, writes the header and starts the writer. Throws RuntimeFailure when the file
  // cannot be written or the thread cannot start.
  void open(const std::string& path, const std::vector<std::string>& columns);
  bool is_open() const { return file_ != nullptr; }

  // one row: call value() `columns` times, then end_row()
  void value(double x) { put(x, false); }
  void value(int x) { put(static_cast<double>(x), true); }  // exact: |int| < 2^53
  template <class Vec>
  void values(const Vec& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) value(static_cast<double>(v[i]));
  }
  // Ends the row. Returns false once a write has failed (disk full, ...); the caller reports it.
  // A row has as many cells as the header (checked in debug builds).
  bool end_row();
  int columns() const { return columns_; }
  int cells() const { return cell_; }  // of the row being written
  // Everything written so far reaches the file. False when a write failed.
  bool flush();
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  // Flushes, stops the writer and closes the file.
  void close();

 private:
  struct Block {
    std::vector<double> cells;           // kRowsPerBlock * columns_
    std::vector<unsigned char> integer;  // 1 where the cell was written as an int
    int rows = 0;
  };
  // a fixed ring of block indices
  struct Queue {
    std::array<int, kBlocks> slot{};
    int head = 0, size = 0;
    void push(int b) {
      slot[static_cast<std::size_t>((head + size) % kBlocks)] = b;
      ++size;
    }
    int pop() {
      const int b = slot[static_cast<std::size_t>(head)];
      head = (head + 1) % kBlocks;
      --size;
      return b;
    }
  };

  void put(double x, bool integer) {
    assert(cell_ < columns_ && "a log row has more cells than the header");
    if (cell_ < columns_) {
      const std::size_t i = static_cast<std::size_t>(current_->rows * columns_ + cell_);
      current_->cells[i] = x;
      current_->integer[i] = integer ? 1 : 0;
    }
    ++cell_;
  }
  void hand_over();  // queues the current block for the writer, takes a free one (waits for it)
  void write_block(const Block& b);  // on the writer thread
  void writer();                     // the writer thread's loop
  bool write_raw(const char* p, std::size_t n);

  std::FILE* file_ = nullptr;
  int columns_ = 0;
  int cell_ = 0;
  std::array<Block, kBlocks> blocks_;
  Block* current_ = nullptr;
  std::vector<char> line_;  // the writer's row buffer

  std::mutex mutex_;
  std::condition_variable to_writer_, to_producer_;
  Queue full_, free_;  // guarded by mutex_
  long flush_asked_ = 0, flush_done_ = 0;
  bool stop_ = false;
  std::atomic<bool> failed_{false};
  std::thread thread_;
};

}  // namespace duet::app
