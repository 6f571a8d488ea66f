#include "csv_log.hpp"

#include <pthread.h>

#include <charconv>
#include <csignal>
#include <system_error>

#include "duet/error.hpp"

namespace duet::app {

void CsvLog::open(const std::string& path, const std::vector<std::string>& columns) {
  close();
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw RuntimeFailure("cannot write the log " + path);
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  failed_.store(false);
  columns_ = static_cast<int>(columns.size());
  cell_ = 0;
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += "\n";
  write_raw(header.data(), header.size());

  const auto cells = static_cast<std::size_t>(kRowsPerBlock * columns_);
  for (Block& b : blocks_) {
    b.cells.assign(cells, 0.0);
    b.integer.assign(cells, 0);
    b.rows = 0;
  }
  line_.assign(static_cast<std::size_t>(columns_) * 32 + 2, '\0');  // 9 digits, sign, exponent, comma
  full_ = Queue{};
  free_ = Queue{};
  for (int b = 1; b < kBlocks; ++b) free_.push(b);
  current_ = &blocks_[0];
  flush_asked_ = flush_done_ = 0;
  stop_ = false;

  // the writer inherits a mask that blocks every signal
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old);
  try {
    thread_ = std::thread([this] { writer(); });
  } catch (const std::system_error& e) {
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    std::fclose(file_);
    file_ = nullptr;
    throw RuntimeFailure("cannot start the log's writer for " + path + ": " + e.what());
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

bool CsvLog::end_row() {
  assert(cell_ == columns_ && "a log row has other than the header's number of cells");
  cell_ = 0;
  if (++current_->rows == kRowsPerBlock) hand_over();
  return !failed();
}

void CsvLog::hand_over() {
  std::unique_lock<std::mutex> lock(mutex_);
  full_.push(static_cast<int>(current_ - blocks_.data()));
  to_writer_.notify_one();
  to_producer_.wait(lock, [this] { return free_.size > 0; });
  current_ = &blocks_[static_cast<std::size_t>(free_.pop())];
}

bool CsvLog::flush() {
  if (!file_) return false;
  if (current_->rows > 0) hand_over();
  std::unique_lock<std::mutex> lock(mutex_);
  const long ticket = ++flush_asked_;
  to_writer_.notify_one();
  // the writer takes the queued blocks before a flush: once it is done, so are they
  to_producer_.wait(lock, [&] { return flush_done_ >= ticket; });
  return !failed();
}

void CsvLog::close() {
  if (!file_) return;
  flush();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  to_writer_.notify_one();
  thread_.join();
  std::fclose(file_);
  file_ = nullptr;
}

void CsvLog::writer() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    to_writer_.wait(lock, [this] { return full_.size > 0 || flush_asked_ != flush_done_ || stop_; });
    if (full_.size > 0) {
      const auto b = static_cast<std::size_t>(full_.pop());
      lock.unlock();
      write_block(blocks_[b]);
      blocks_[b].rows = 0;
      lock.lock();
      free_.push(static_cast<int>(b));
      to_producer_.notify_one();
    } else if (flush_asked_ != flush_done_) {
      const long asked = flush_asked_;
      lock.unlock();
      if (std::fflush(file_) != 0) failed_.store(true, std::memory_order_release);
      lock.lock();
      flush_done_ = asked;
      to_producer_.notify_one();
    } else {
      return;  // stop_, with nothing left
    }
  }
}

void CsvLog::write_block(const Block& b) {
  char* const line = line_.data();
  char* const end = line + line_.size() - 1;
  for (int r = 0; r < b.rows; ++r) {
    const std::size_t first = static_cast<std::size_t>(r * columns_);
    char* p = line;
    for (int c = 0; c < columns_; ++c) {
      if (c) *p++ = ',';
      const double x = b.cells[first + static_cast<std::size_t>(c)];
      p = b.integer[first + static_cast<std::size_t>(c)]
              ? std::to_chars(p, end, static_cast<long long>(x)).ptr
              : std::to_chars(p, end, x, std::chars_format::general, 9).ptr;
    }
    *p++ = '\n';
    write_raw(line, static_cast<std::size_t>(p - line));
  }
}

bool CsvLog::write_raw(const char* p, std::size_t n) {
  if (failed()) return false;
  if (std::fwrite(p, 1, n, file_) != n) failed_.store(true, std::memory_order_release);
  return !failed();
}

}  // namespace duet::app
