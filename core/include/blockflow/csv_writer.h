// Streams logged rows as CSV: `time,<columns...>`, shortest round-trip doubles, buffered.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace blockflow {

class CsvWriter {
 public:
  // Writes to `out`, which the caller owns and closes.
  explicit CsvWriter(std::FILE* out);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void write_header(const std::vector<std::string>& columns);
  void begin_row(double time);
  void value(double v);
  void empty();  // a column not due at this row
  void end_row();
  // Returns false when a write failed (disk full, closed pipe).
  bool flush();
  long rows() const { return rows_; }

 private:
  void reserve(std::size_t n);
  void put_number(double v);

  std::FILE* out_;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  long rows_ = 0;
  bool ok_ = true;
};

}  // namespace blockflow
