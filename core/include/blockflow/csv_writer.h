// Streams logged rows as CSV: `time,<columns...>`, shortest round-trip doubles, an empty
// field for a column not due at a row. The numbers are formatted and written on a thread
// of the writer's own, so that a run logging at every step pays little more than a copy
// of each row; memory stays bounded (a few MiB of rows queued for it).
#pragma once

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "blockflow/log_sink.h"

namespace blockflow {

class CsvWriter final : public LogSink {
 public:
  // Writes to `out`, which the caller owns and closes after this writer is gone.
  explicit CsvWriter(std::FILE* out);
  ~CsvWriter() override;  // flushes
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void columns(const std::vector<std::string>& names) override;
  void row(double time, std::span<const double> values) override;
  // Waits until every row so far is written and flushed; false once any write has failed
  // (disk full, closed pipe).
  bool flush();
  long rows() const { return rows_; }

 private:
  void hand_off();     // the rows filled so far, to the formatter
  void format_loop();  // the formatter thread
  struct LastNumber;
  static std::size_t format(double v, LastNumber& l);
  void write(const std::vector<double>& numbers, std::vector<char>& text,
             std::vector<LastNumber>& last);

  std::FILE* out_;
  std::size_t row_size_ = 1;     // numbers per row: time and the columns (set while idle)
  std::vector<double> filling_;  // rows being filled by the run's thread
  long rows_ = 0;

  // On cache lines of their own: the run's thread writes the members above at every row.
  alignas(64) std::mutex mutex_;  // guards what follows
  std::condition_variable wake_, idle_;
  std::deque<std::vector<double>> pending_;  // batches handed off, oldest first
  std::vector<std::vector<double>> spare_;   // emptied batches, for reuse
  bool formatting_ = false;
  bool stopping_ = false;
  bool ok_ = true;
  std::thread formatter_;  // last: starts once the members above exist
};

}  // namespace blockflow
