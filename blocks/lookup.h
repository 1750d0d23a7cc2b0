// Lookup tables; both inherit their sample time from their inputs.
//   Lookup1D  y = table(u) over breakpoints, element-wise over a vector u
//   Lookup2D  y = table(u1, u2): u1 along the rows (row_breakpoints), u2 along the columns
//             (column_breakpoints); bilinear; element-wise, a scalar input expanding
// interpolation: linear, nearest (the nearest breakpoint's value, the higher one at a tie)
// or flat (the value at the breakpoint at or below u). extrapolation: clip (the end values)
// or linear (the end segments extended; linear interpolation only). Where the piece of the
// table that applies changes there is a zero crossing, the piece held in modes() while
// hold_mode() is true: linear has kinks at the breakpoints (the ends too when clipping),
// nearest jumps at the midpoints between breakpoints, flat at the breakpoints after the
// first.
#pragma once

#include <vector>

#include "blockflow/registry.h"

namespace blockflow::blocks {

enum class Interpolation { kLinear, kNearest, kFlat };
enum class Extrapolation { kClip, kLinear };

// One axis of a table: its breakpoints (strictly increasing, at least 2) and the inputs at
// which the piece of the table that applies changes: for nearest and flat the entry, for
// linear the segment (a kink: each breakpoint, the ends too when clipping).
class LookupAxis {
 public:
  // Throws BlockError naming `parameter` when the breakpoints are not strictly increasing.
  LookupAxis(Eigen::VectorXd breakpoints, const char* parameter, Interpolation interpolation,
             Extrapolation extrapolation);
  int size() const { return static_cast<int>(breakpoints_.size()); }
  // The piece that applies at u: the number of jump points at or below it. A block holds
  // it through a step (a mode) and the engine locates where it changes.
  int piece(double u) const;
  // Linear interpolation on piece k, at u: the segment [s, s + 1] and the fraction along it
  // (outside [0, 1] when u has left the piece, inside a step; 0 or 1 on a clipped end).
  int segment(int k, double u, double* fraction) const;
  const std::vector<double>& jumps() const { return jumps_; }

 private:
  Eigen::VectorXd breakpoints_;
  std::vector<double> jumps_;
  bool clip_;
};

class Lookup1D final : public Block {
 public:
  // <block type="Lookup1D" name="map" breakpoints="0, 1, 2" table="0, 10, 15"/>
  Lookup1D(Eigen::VectorXd breakpoints, Eigen::VectorXd table, Interpolation interpolation,
           Extrapolation extrapolation);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  LookupAxis axis_;
  Eigen::VectorXd table_;
  Interpolation interpolation_;
};

class Lookup2D final : public Block {
 public:
  // <block type="Lookup2D" name="map" row_breakpoints="0, 1" column_breakpoints="0, 1, 2"
  //        table="0, 1, 2; 10, 11, 12"/>
  Lookup2D(Eigen::VectorXd row_breakpoints, Eigen::VectorXd column_breakpoints,
           Eigen::MatrixXd table, bool table_has_rows, Interpolation interpolation,
           Extrapolation extrapolation);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  LookupAxis rows_, columns_;
  Eigen::MatrixXd table_;
  Interpolation interpolation_;
};

void register_lookup_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
