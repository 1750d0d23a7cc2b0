// A signal played back from a CSV file.
//   FromFile  y(t) = the named columns of a file with a header `time,NAME,...` (as blockflow
//             writes its logs), interpolated linearly between the file's times or held from
//             the last row at or before t (zoh); outside the file's times held, zero or an
//             error
// The file is read once, when the block is built (its path relative to the diagram's
// directory). Each of the file's times is a zero crossing (t - the next time, the segment
// held in modes() while hold_mode() is true, as RepeatingSequence's breakpoints), so an
// error-controlled solver never steps over a kink or a jump. Rows with equal times make a
// jump: the later row holds from then on. A major step at a time sees the segment after it,
// a solver stage there the one before: so extrapolation zero gives 0 at the last time itself.
#pragma once

#include <string>
#include <vector>

#include "blockflow/registry.h"

namespace blockflow::blocks {

// The columns of a CSV file that were asked for, row by row.
struct TimeSeries {
  std::vector<double> times;  // nondecreasing, finite
  Eigen::MatrixXd values;     // one row per column asked for, one column per row of the file
};

// Reads `columns` of the CSV file at `path` (a header, then one row per time; the first
// column is the time). Throws BlockError: about the file ("cannot read the CSV file ..."),
// or about a row, its message then starting `PATH:LINE: `. A row whose asked-for cells are
// all empty (a log's row for a signal of another rate) is skipped.
TimeSeries read_time_series(const std::string& path, const std::vector<std::string>& columns);

class FromFile final : public Block {
 public:
  enum class Interpolation { kLinear, kZoh };
  enum class Extrapolation { kHold, kZero, kError };

  // <block type="FromFile" name="u" file="input.csv" column="u, v" interpolation="zoh"/>
  FromFile(TimeSeries series, Interpolation interpolation, Extrapolation extrapolation);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

  // The file's times: the instants the engine must land on. Public for the tests.
  const std::vector<double>& times() const { return times_; }

 private:
  // The segment at t: how many of the times are at or before t at a major step (a time at t
  // has been passed), before t at a stage. 0: before the first; size(): after the last.
  int segment(double t, bool major) const;
  std::vector<double> times_;
  Eigen::MatrixXd values_;  // as TimeSeries::values
  Interpolation interpolation_;
  Extrapolation extrapolation_;
};

// The file parameter's path as the block reads it: an absolute one as written, a relative
// one from the directory of `diagram` (the file the block is written in; the working
// directory when empty).
std::string resolve_data_path(const std::string& file, const std::string& diagram);

void register_from_file_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
