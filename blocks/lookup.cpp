#include "lookup.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>
#include "choice.h"
#include "elementwise.h"

#include "blockflow/error.h"
#include "blockflow/text.h"

namespace blockflow::blocks {
namespace {

void check_finite(const Eigen::MatrixXd& values, const std::string& parameter) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values(i))) {
      throw BlockError(parameter + " has a value that is not finite (" + number_text(values(i)) +
                       ")");
    }
  }
}

Interpolation parse_interpolation(const std::string& text) {
  return choice_of<Interpolation>("interpolation", text, {"linear", "nearest", "flat"});
}

Extrapolation parse_extrapolation(const std::string& text, Interpolation interpolation) {
  const auto e = choice_of<Extrapolation>("extrapolation", text, {"clip", "linear"});
  if (e == Extrapolation::kLinear && interpolation != Interpolation::kLinear) {
    throw BlockError(
        "extrapolation 'linear' takes interpolation 'linear': a nearest or flat table has no "
        "slope to extend; use extrapolation 'clip'");
  }
  return e;
}

}  // namespace

// --- LookupAxis -------------------------------------------------------------------------

LookupAxis::LookupAxis(Eigen::VectorXd breakpoints, const char* parameter,
                       Interpolation interpolation, Extrapolation extrapolation)
    : breakpoints_(std::move(breakpoints)), clip_(extrapolation == Extrapolation::kClip) {
  const std::string name = parameter;
  if (breakpoints_.size() < 2) {
    throw BlockError(name + " needs at least 2 values (got " + std::to_string(breakpoints_.size()) +
                     ")");
  }
  check_finite(breakpoints_, name);
  for (Eigen::Index i = 1; i < breakpoints_.size(); ++i) {
    if (!(breakpoints_[i] > breakpoints_[i - 1])) {
      throw BlockError(name + " must be strictly increasing, but value " + std::to_string(i + 1) +
                       " (" + number_text(breakpoints_[i]) + ") is not above value " +
                       std::to_string(i) + " (" + number_text(breakpoints_[i - 1]) + ")");
    }
  }
  const int n = size();
  if (interpolation == Interpolation::kNearest) {
    for (int i = 0; i + 1 < n; ++i) {
      jumps_.push_back(breakpoints_[i] + (breakpoints_[i + 1] - breakpoints_[i]) / 2);
    }
  } else if (interpolation == Interpolation::kFlat) {
    for (int i = 1; i < n; ++i) jumps_.push_back(breakpoints_[i]);
  } else {
    // Linear: kinks, which an error-controlled solver would step over and smear.
    for (int i = clip_ ? 0 : 1; i < (clip_ ? n : n - 1); ++i) jumps_.push_back(breakpoints_[i]);
  }
}

int LookupAxis::piece(double u) const {
  return static_cast<int>(std::upper_bound(jumps_.begin(), jumps_.end(), u) - jumps_.begin());
}

int LookupAxis::segment(int k, double u, double* fraction) const {
  const int n = size();
  const double* b = breakpoints_.data();
  if (clip_ && (k == 0 || k == n)) {  // held at an end
    *fraction = k == 0 ? 0 : 1;
    return k == 0 ? 0 : n - 2;
  }
  const int s = clip_ ? k - 1 : k;
  *fraction = (u - b[s]) / (b[s + 1] - b[s]);
  return s;
}

// --- Lookup1D ---------------------------------------------------------------------------

Lookup1D::Lookup1D(Eigen::VectorXd breakpoints, Eigen::VectorXd table, Interpolation interpolation,
                   Extrapolation extrapolation)
    : axis_(std::move(breakpoints), "breakpoints", interpolation, extrapolation),
      table_(std::move(table)),
      interpolation_(interpolation) {
  if (table_.size() != axis_.size()) {
    throw BlockError("table has " + std::to_string(table_.size()) +
                     " values, but breakpoints has " + std::to_string(axis_.size()) +
                     "; give one value per breakpoint");
  }
  check_finite(table_, "table");
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Lookup1D::configure(Configuration& config) {
  const int u = config.input_width(0);
  config.set_mode_count(u);  // the piece chosen, per element
  config.set_zero_crossing_count(u * static_cast<int>(axis_.jumps().size()));
}

void Lookup1D::output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    if (std::isnan(u[i])) {
      y[i] = u[i];
      continue;
    }
    int k = 0;
    if (c.hold_mode()) {  // the piece of the last major step, until the crossing is found
      k = static_cast<int>(mode[i]);
    } else {
      k = axis_.piece(u[i]);
      if (c.major_step()) mode[i] = k;
    }
    if (interpolation_ != Interpolation::kLinear) {
      y[i] = table_[k];
      continue;
    }
    double f = 0;
    const int s = axis_.segment(k, u[i], &f);
    y[i] = std::lerp(table_[s], table_[s + 1], f);
  }
}

void Lookup1D::zero_crossings(Context& c, std::span<double> g) const {
  const auto u = c.input(0);
  const std::vector<double>& jumps = axis_.jumps();
  std::size_t n = 0;
  for (int i = 0; i < u.size(); ++i) {
    for (double j : jumps) g[n++] = u[i] - j;
  }
}

// --- Lookup2D ---------------------------------------------------------------------------

Lookup2D::Lookup2D(Eigen::VectorXd row_breakpoints, Eigen::VectorXd column_breakpoints,
                   Eigen::MatrixXd table, bool table_has_rows, Interpolation interpolation,
                   Extrapolation extrapolation)
    : rows_(std::move(row_breakpoints), "row_breakpoints", interpolation, extrapolation),
      columns_(std::move(column_breakpoints), "column_breakpoints", interpolation, extrapolation),
      table_(std::move(table)),
      interpolation_(interpolation) {
  if (table_.rows() != rows_.size() || table_.cols() != columns_.size()) {
    throw BlockError("table is " + std::to_string(table_.rows()) + " x " +
                     std::to_string(table_.cols()) + ", but row_breakpoints has " +
                     std::to_string(rows_.size()) + " values and column_breakpoints " +
                     std::to_string(columns_.size()) +
                     "; give one row per row breakpoint, one column per column breakpoint" +
                     (table_has_rows ? "" : ", rows separated by ';'"));
  }
  check_finite(table_, "table");
  declare_input("u1");
  declare_input("u2");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Lookup2D::configure(Configuration& config) {
  Block::configure(config);  // u1 and u2 as wide as y, or scalar
  const int y = config.output_width(0);
  config.set_mode_count(2 * y);  // the row and column chosen, per element
  config.set_zero_crossing_count(y *
                                 static_cast<int>(rows_.jumps().size() + columns_.jumps().size()));
}

void Lookup2D::output(Context& c) const {
  const auto u1 = c.input(0), u2 = c.input(1);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    const double a = at(u1, i), b = at(u2, i);
    if (std::isnan(a) || std::isnan(b)) {
      y[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    int r = 0, k = 0;
    if (c.hold_mode()) {  // the pieces of the last major step, until the crossing is found
      r = static_cast<int>(mode[2 * i]);
      k = static_cast<int>(mode[2 * i + 1]);
    } else {
      r = rows_.piece(a);
      k = columns_.piece(b);
      if (c.major_step()) {
        mode[2 * i] = r;
        mode[2 * i + 1] = k;
      }
    }
    if (interpolation_ != Interpolation::kLinear) {
      y[i] = table_(r, k);
      continue;
    }
    double fr = 0, fc = 0;
    const int sr = rows_.segment(r, a, &fr), sc = columns_.segment(k, b, &fc);
    y[i] = std::lerp(std::lerp(table_(sr, sc), table_(sr, sc + 1), fc),
                     std::lerp(table_(sr + 1, sc), table_(sr + 1, sc + 1), fc), fr);
  }
}

void Lookup2D::zero_crossings(Context& c, std::span<double> g) const {
  const auto u1 = c.input(0), u2 = c.input(1);
  std::size_t n = 0;
  for (int e = 0; e < c.output_width(0); ++e) {
    for (double j : rows_.jumps()) g[n++] = at(u1, e) - j;
    for (double j : columns_.jumps()) g[n++] = at(u2, e) - j;
  }
}

// --- Registration -----------------------------------------------------------------------

void register_lookup_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  const char* interpolation_doc =
      "linear, nearest (the higher breakpoint at a tie) or flat (the breakpoint at or below)";
  const char* extrapolation_doc =
      "clip (the end values) or linear (the end segments extended; linear interpolation only)";
  registry.add(
      {"Lookup1D",
       "a 1-D lookup table, element-wise: y = table(u) over breakpoints",
       {{"breakpoints", K::kVector, "0, 1", "at least 2 values, strictly increasing"},
        {"table", K::kVector, "0, 1", "one output per breakpoint"},
        {"interpolation", K::kText, "linear", interpolation_doc},
        {"extrapolation", K::kText, "clip", extrapolation_doc}},
       {{"u", "any width"}},
       {{"y", "the table at u, per element; nearest and flat: zero crossings where y jumps"}},
       [](const ParameterValues& p) {
         const Interpolation interpolation = parse_interpolation(p.text("interpolation"));
         return std::make_unique<Lookup1D>(
             p.vector("breakpoints"), p.vector("table"), interpolation,
             parse_extrapolation(p.text("extrapolation"), interpolation));
       },
       "u minus each breakpoint where the piece of the table changes: the kinks (linear), the "
       "midpoints (nearest), the breakpoints after the first (flat)"});
  registry.add(
      {"Lookup2D",
       "a 2-D lookup table, bilinear: y = table(u1, u2), u1 along rows, u2 along columns",
       {{"row_breakpoints", K::kVector, "0, 1", "u1's, at least 2, strictly increasing"},
        {"column_breakpoints", K::kVector, "0, 1", "u2's, at least 2, strictly increasing"},
        {"table", K::kMatrix, "0, 1; 1, 2",
         "rows x columns, one row per row breakpoint, rows separated by ';'"},
        {"interpolation", K::kText, "linear", interpolation_doc},
        {"extrapolation", K::kText, "clip", extrapolation_doc}},
       {{"u1", "the row input, any width"}, {"u2", "the column input; u1's width, or scalar"}},
       {{"y",
         "the table at (u1, u2), per element; nearest and flat: zero crossings where y "
         "jumps"}},
       [](const ParameterValues& p) {
         const Interpolation interpolation = parse_interpolation(p.text("interpolation"));
         return std::make_unique<Lookup2D>(
             p.vector("row_breakpoints"), p.vector("column_breakpoints"), p.matrix("table"),
             p.has_rows("table"), interpolation,
             parse_extrapolation(p.text("extrapolation"), interpolation));
       },
       "u1 and u2 minus their axes' breakpoints where the piece changes, as Lookup1D's"});
}

}  // namespace blockflow::blocks
