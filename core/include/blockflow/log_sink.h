// Where a run's logged rows go: a CSV file (CsvWriter), memory (SignalTable), or anything
// else that takes one row at a time.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

class LogSink {
 public:
  virtual ~LogSink() = default;
  // Called once, before the first row: the logged columns' names (time excluded).
  virtual void columns(const std::vector<std::string>& names) = 0;
  // One row: each column's value at `time`, or NaN for a column not due then (a signal is
  // never NaN: the simulator stops on a non-finite one before logging it).
  virtual void row(double time, std::span<const double> values) = 0;
};

// The rows in memory, for metrics, sweeps, tests and benchmarks.
class SignalTable final : public LogSink {
 public:
  void columns(const std::vector<std::string>& names) override;
  void row(double time, std::span<const double> values) override;

  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return times_.size(); }
  const std::vector<double>& times() const { return times_; }
  // The index of a column by name, or -1.
  int find(std::string_view name) const;
  // A value; NaN where the column was not due.
  double at(std::size_t row, int column) const {
    return values_[row * names_.size() + static_cast<std::size_t>(column)];
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> times_;
  std::vector<double> values_;  // row after row
};

}  // namespace blockflow

BLOCKFLOW_API_END
