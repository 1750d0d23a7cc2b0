// Streams logged rows as CSV: `time,<columns...>`, shortest round-trip doubles, an empty
// field for a column not due at a row. The numbers are formatted and written on a thread
// of the writer's own, so that a run logging at every step pays little more than a copy
// of each row; when that thread falls behind, the run's thread formats batches too, and
// they are written in order. Memory stays bounded (about 6 MiB of rows and texts queued).
#pragma once

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "blockflow/export.h"
#include "blockflow/log_sink.h"

BLOCKFLOW_API_BEGIN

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
  // Batches the run's thread formatted itself, the queue being full (see hand_off()).
  long batches_formatted_by_caller() const { return formatted_by_caller_; }

 private:
  struct LastNumber;
  // A batch's text, formatted by either thread, waiting for its turn to be written.
  struct Formatted {
    long sequence;
    std::vector<char> text;
  };
  struct Batch {
    long sequence;
    std::vector<double> numbers;
  };

  void hand_off();     // the rows filled so far, to the formatter
  void format_loop();  // the formatter thread
  static std::size_t format(double v, LastNumber& l);
  // The text of a batch's rows (its size set to what it holds).
  void format_batch(const std::vector<double>& numbers, std::vector<char>& text,
                    std::vector<LastNumber>& last) const;
  // Writes the formatted batches that are next in order; the formatter thread alone
  // writes, with `lock` (on mutex_) held on entry and on return.
  void write_ready(std::unique_lock<std::mutex>& lock);
  // With mutex_ held: the text the file takes next, if formatted; a buffer to reuse.
  std::vector<Formatted>::iterator next_to_write();
  std::vector<char> spare_text();

  std::FILE* out_;
  std::size_t row_size_ = 1;     // numbers per row: time and the columns (set while idle)
  std::vector<double> filling_;  // rows being filled by the run's thread
  long rows_ = 0;
  long handed_off_ = 0;  // batches, the sequence number of the next one
  long formatted_by_caller_ = 0;
  std::vector<char> caller_text_;  // the run's thread's, when it formats a batch itself
  std::vector<LastNumber> caller_last_;
  // On cache lines of their own: the run's thread writes the members above at every row.
  alignas(64) std::mutex mutex_;  // guards what follows
  std::condition_variable wake_, idle_;
  std::deque<Batch> pending_;               // handed off, not yet formatted, oldest first
  std::vector<Formatted> ready_;            // formatted, waiting for an older batch
  long next_written_ = 0;                   // the sequence number the file takes next
  std::vector<std::vector<double>> spare_;  // emptied batches, for reuse
  std::vector<std::vector<char>> spare_texts_;
  bool busy_ = false;  // the formatter thread is formatting or writing
  bool stopping_ = false;
  bool ok_ = true;
  std::thread formatter_;  // last: starts once the members above exist
};

}  // namespace blockflow

BLOCKFLOW_API_END
