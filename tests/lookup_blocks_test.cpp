// The lookup tables (blocks/lookup.h): ports and widths, feedthrough, outputs against hand
// interpolation at many points (extrapolation included), parameter errors pinned as text,
// and runs whose jumps the engine must locate.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "blockflow/expression.h"
#include "library.h"
#include "lookup.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

struct Counts {
  int width, modes, crossings;
};
Counts declared(Block& block, std::vector<int> inputs) {
  std::vector<int> out{block.outputs()[0].width};
  block.infer_output_widths(inputs, out);
  Configuration config(inputs, out);
  block.configure(config);
  return {out[0], config.mode_count(), config.zero_crossing_count()};
}

std::string error_of(const std::string& block) {
  return compile_error(diagram(block));
}

// --- The hand interpolation, by a different road than the blocks' (a scan, not a search) ---

using Points = std::vector<double>;

// Which breakpoint nearest/flat picks on one axis; the segment and fraction linear uses.
int hand_entry(const Points& b, double u, const std::string& interpolation) {
  const int n = static_cast<int>(b.size());
  if (interpolation == "flat") {
    int i = 0;
    for (int k = 0; k < n; ++k) {
      if (b[k] <= u) i = k;
    }
    return i;
  }
  int best = 0;  // nearest; a tie goes to the higher breakpoint
  for (int k = 1; k < n; ++k) {
    if (std::abs(u - b[k]) <= std::abs(u - b[best])) best = k;
  }
  return best;
}
int hand_segment(const Points& b, double& u, bool clip, double* fraction) {
  const int n = static_cast<int>(b.size());
  if (clip) u = std::min(std::max(u, b[0]), b[n - 1]);
  int i = 0;
  while (i < n - 2 && u > b[i + 1]) ++i;
  *fraction = (u - b[i]) / (b[i + 1] - b[i]);
  return i;
}

double hand_1d(const Points& b, const Points& table, double u, const std::string& interpolation,
               bool clip) {
  if (interpolation != "linear") return table[hand_entry(b, u, interpolation)];
  double f = 0;
  const int i = hand_segment(b, u, clip, &f);
  return table[i] + f * (table[i + 1] - table[i]);
}

double hand_2d(const Points& rows, const Points& cols, const std::vector<Points>& table, double u1,
               double u2, const std::string& interpolation, bool clip) {
  if (interpolation != "linear") {
    return table[hand_entry(rows, u1, interpolation)][hand_entry(cols, u2, interpolation)];
  }
  double fr = 0, fc = 0;
  const int r = hand_segment(rows, u1, clip, &fr);
  const int c = hand_segment(cols, u2, clip, &fc);
  return (1 - fr) * (1 - fc) * table[r][c] + (1 - fr) * fc * table[r][c + 1] +
         fr * (1 - fc) * table[r + 1][c] + fr * fc * table[r + 1][c + 1];
}

// The exact integral over [0, T] of a function linear between the points `breaks` (and
// possibly jumping there): two-point Gauss-Legendre on each piece, exact for lines.
double piecewise_integral(const std::function<double(double)>& f, Points breaks, double T) {
  breaks.push_back(0);
  breaks.push_back(T);
  std::sort(breaks.begin(), breaks.end());
  double sum = 0;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double a = std::max(0.0, breaks[i]), b = std::min(T, breaks[i + 1]);
    if (!(b > a)) continue;
    const double m = (a + b) / 2, h = (b - a) / 2, x = h / std::sqrt(3.0);
    sum += h * (f(m - x) + f(m + x));
  }
  return sum;
}

const Points kBreakpoints = {0, 0.5, 2, 3};
const Points kTable = {1, -1, 4, 4.5};
const char* kBreakpointsText = "0, 0.5, 2, 3";
const char* kTableText = "1, -1, 4, 4.5";

// -1.5 to 4.5 by 1/16: every breakpoint and every midpoint (0.25, 1.25, 2.5) exactly.
Points grid(double from, double to, double by) {
  Points u;
  for (double x = from; x <= to + 1e-12; x += by) u.push_back(x);
  return u;
}

}  // namespace

// --- Lookup1D ---------------------------------------------------------------------------

TEST_CASE("Lookup1D: ports, widths, feedthrough, crossings per interpolation", "[blocks][lookup]") {
  const auto block = make_builtin_block("Lookup1D");
  REQUIRE(block->inputs().size() == 1);
  CHECK(block->inputs()[0].name == "u");
  CHECK(block->inputs()[0].feedthrough == Feedthrough::kDirect);
  REQUIRE(block->outputs().size() == 1);
  CHECK(block->outputs()[0].name == "y");
  CHECK(block->outputs()[0].depends_on.on_direct_inputs());
  const Counts linear = declared(*block, {5});
  CHECK(linear.width == 5);
  CHECK(linear.modes == 5);          // the segment held through a step, per element
  CHECK(linear.crossings == 5 * 2);  // a kink at each clipped end of the default table
  for (const char* interpolation : {"nearest", "flat"}) {
    INFO(interpolation);
    const auto jumping = make_builtin_block("Lookup1D", {{"breakpoints", kBreakpointsText},
                                                         {"table", kTableText},
                                                         {"interpolation", interpolation}});
    const Counts c = declared(*jumping, {5});
    CHECK(c.modes == 5);
    CHECK(c.crossings == 5 * 3);  // three jump points per element
  }
}

TEST_CASE("Lookup1D: every interpolation and extrapolation against hand interpolation",
          "[blocks][lookup]") {
  const Points u = grid(-1.5, 4.5, 1.0 / 16);
  const int n = static_cast<int>(u.size());
  for (const auto& [interpolation, extrapolation] :
       std::vector<std::pair<std::string, std::string>>{{"linear", "clip"},
                                                        {"linear", "linear"},
                                                        {"Linear", "Clip"},
                                                        {"nearest", "clip"},
                                                        {"flat", "clip"}}) {
    INFO(interpolation << ", " << extrapolation);
    const auto block = make_builtin_block("Lookup1D", {{"breakpoints", kBreakpointsText},
                                                       {"table", kTableText},
                                                       {"interpolation", interpolation},
                                                       {"extrapolation", extrapolation}});
    BlockHarness h(*block, {n});
    h.set_input(0, u);
    h.output();
    const bool clip = extrapolation == "clip" || extrapolation == "Clip";
    const std::string method = interpolation == "Linear" ? "linear" : interpolation;
    double worst = 0;
    for (int i = 0; i < n; ++i) {
      const double exact = hand_1d(kBreakpoints, kTable, u[i], method, clip);
      INFO("u = " << u[i]);
      CHECK(std::abs(h.value(0, i) - exact) <= 1e-14 * std::max(1.0, std::abs(exact)));
      worst = std::max(worst, std::abs(h.value(0, i) - exact));
    }
    WARN("Lookup1D " << interpolation << "/" << extrapolation << " at " << n
                     << " points: max |y - hand| = " << worst);
  }
  // Spot values a reader can check: the table at its breakpoints, a tie, the ends.
  const auto nearest = make_builtin_block(
      "Lookup1D",
      {{"breakpoints", kBreakpointsText}, {"table", kTableText}, {"interpolation", "nearest"}});
  BlockHarness h(*nearest, {5});
  h.set_input(0, {0.25, 0.2499, 1.25, -7, 9});
  h.output();
  CHECK(std::vector<double>{h.value(0, 0), h.value(0, 1), h.value(0, 2), h.value(0, 3),
                            h.value(0, 4)} == std::vector<double>{-1, 1, 4, 1, 4.5});
  const auto linear = make_builtin_block(
      "Lookup1D",
      {{"breakpoints", kBreakpointsText}, {"table", kTableText}, {"extrapolation", "linear"}});
  BlockHarness hl(*linear, {3});
  hl.set_input(0, {-1, 1.25, 4});
  hl.output();
  CHECK(hl.value(0, 0) == 5);    // 1 + (-1) * (-4)
  CHECK(hl.value(0, 1) == 1.5);  // halfway from -1 to 4
  CHECK(hl.value(0, 2) == 5);    // 4.5 + 0.5
}

TEST_CASE("Lookup1D: parameter errors", "[blocks][lookup]") {
  CHECK(error_of(R"(<block type="Lookup1D" name="m" breakpoints="0, 2, 1" table="1, 2, 3"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D): breakpoints must be strictly increasing, but "
        "value 3 (1) is not above value 2 (2)");
  CHECK(error_of(R"(<block type="Lookup1D" name="m" breakpoints="0, 1, 1" table="1, 2, 3"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D): breakpoints must be strictly increasing, but "
        "value 3 (1) is not above value 2 (1)");
  CHECK(error_of(R"(<block type="Lookup1D" name="m" breakpoints="0, 1, 2" table="1, 2"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D): table has 2 values, but breakpoints has 3; "
        "give one value per breakpoint");
  CHECK(error_of(R"(<block type="Lookup1D" name="m" breakpoints="0" table="1"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D): breakpoints needs at least 2 values (got 1)");
  // A diagram's non-finite values the compiler refuses before the block sees them; a
  // factory called directly (a program building blocks itself) gets the block's own error.
  CHECK(error_of(R"(<block type="Lookup1D" name="m" table="1, inf"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D), parameter 'table': 'inf' is not a finite "
        "number");
  using blocks::Extrapolation, blocks::Interpolation;
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(blocks::Lookup1D(Eigen::Vector2d(0, 1), Eigen::Vector2d(1, inf),
                                     Interpolation::kLinear, Extrapolation::kClip),
                    "table has a value that is not finite (inf)");
  CHECK_THROWS_WITH(blocks::Lookup1D(Eigen::Vector2d(std::nan(""), 1), Eigen::Vector2d(1, 2),
                                     Interpolation::kLinear, Extrapolation::kClip),
                    "breakpoints has a value that is not finite (nan)");
  CHECK(error_of(R"(<block type="Lookup1D" name="m" interpolation="cubic"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D): interpolation must be 'linear', 'nearest' or "
        "'flat', not 'cubic'");
  CHECK(error_of(R"(<block type="Lookup1D" name="m" interpolation="nearst"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D): interpolation must be 'linear', 'nearest' or "
        "'flat', not 'nearst'; did you mean 'nearest'?");
  CHECK(error_of(R"(<block type="Lookup1D" name="m" extrapolation="hold"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D): extrapolation must be 'clip' or 'linear', not "
        "'hold'");
  CHECK(error_of(
            R"(<block type="Lookup1D" name="m" interpolation="flat" extrapolation="linear"/>)") ==
        "test.xml:3: error: block 'm' (Lookup1D): extrapolation 'linear' takes interpolation "
        "'linear': a nearest or flat table has no slope to extend; use extrapolation 'clip'");
}

TEST_CASE("Lookup1D: a Clock through each interpolation, integrated across the jumps",
          "[blocks][lookup][zc]") {
  // Over [0, 3.5] the Clock passes the jump points of nearest (0.25, 1.25, 2.5) and of flat
  // (0.5, 2, 3) once each; linear has kinks at the breakpoints (0.5, 2, 3 after the start),
  // located as crossings too: stepped over, they cost dopri5 some 5e-8 here at rtol 1e-10.
  const std::map<std::string, std::pair<Points, int>> cases = {{"nearest", {{0.25, 1.25, 2.5}, 3}},
                                                               {"flat", {{0.5, 2, 3}, 3}},
                                                               {"linear", {kBreakpoints, 3}}};
  for (const auto& [interpolation, expected] : cases) {
    INFO(interpolation);
    const std::string body = std::string(R"(<block type="Clock" name="t"/>
      <block type="Lookup1D" name="map" breakpoints=")") +
                             kBreakpointsText + R"(" table=")" + kTableText +
                             R"(" interpolation=")" + interpolation + R"("/>
      <block type="Integrator" name="area"/>
      <connect from="t" to="map"/><connect from="map" to="area"/>
      <log signal="area" name="area"/>)";
    const auto f = [&](double t) { return hand_1d(kBreakpoints, kTable, t, interpolation, true); };
    const Table run = run_text(
        diagram(body, R"(<simulation stop="3.5" solver="dopri5" rtol="1e-10" atol="1e-12"/>)"));
    CHECK(run.summary.zero_crossings == expected.second);
    double worst = 0;
    const std::vector<double> time = run.times(), area = run.column("area");
    for (std::size_t i = 0; i < time.size(); ++i) {
      worst = std::max(worst, std::abs(area[i] - piecewise_integral(f, expected.first, time[i])));
    }
    WARN("Lookup1D " << interpolation << " on a Clock: max |area - exact| = " << worst);
    CHECK(worst < 1e-12);
  }
}

// --- Lookup2D ---------------------------------------------------------------------------

namespace {
const Points kRows = {0, 1, 3};
const Points kCols = {-1, 0, 2, 2.5};
const std::vector<Points> kTable2 = {{0, 1, 2, 3}, {10, 12, 15, 11}, {-4, 0, 4, 8}};
const char* kRowsText = "0, 1, 3";
const char* kColsText = "-1, 0, 2, 2.5";
const char* kTable2Text = "0, 1, 2, 3; 10, 12, 15, 11; -4, 0, 4, 8";
}  // namespace

TEST_CASE("Lookup2D: ports, widths, feedthrough, crossings per interpolation", "[blocks][lookup]") {
  const auto block = make_builtin_block("Lookup2D");
  REQUIRE(block->inputs().size() == 2);
  CHECK(block->inputs()[0].name == "u1");
  CHECK(block->inputs()[1].name == "u2");
  CHECK(block->inputs()[1].feedthrough == Feedthrough::kDirect);
  CHECK(block->outputs()[0].depends_on.on_direct_inputs());
  const Counts linear = declared(*block, {3, 1});
  CHECK(linear.width == 3);
  CHECK(linear.modes == 3 * 2);
  CHECK(linear.crossings == 3 * (2 + 2));  // each axis's clipped ends, per element
  const auto flat = make_builtin_block("Lookup2D", {{"row_breakpoints", kRowsText},
                                                    {"column_breakpoints", kColsText},
                                                    {"table", kTable2Text},
                                                    {"interpolation", "flat"}});
  const Counts c = declared(*flat, {1, 3});
  CHECK(c.width == 3);
  CHECK(c.modes == 2 * 3);
  CHECK(c.crossings == 3 * (2 + 3));  // per element: 2 row jumps, 3 column jumps
}

TEST_CASE("Lookup2D: bilinear, nearest and flat against hand interpolation on a grid",
          "[blocks][lookup]") {
  Points u1, u2;
  for (double a : grid(-1, 4, 0.25)) {
    for (double b : grid(-2, 3.5, 0.25)) {
      u1.push_back(a);
      u2.push_back(b);
    }
  }
  const int n = static_cast<int>(u1.size());
  for (const auto& [interpolation, extrapolation] :
       std::vector<std::pair<std::string, std::string>>{
           {"linear", "clip"}, {"linear", "linear"}, {"nearest", "clip"}, {"flat", "clip"}}) {
    INFO(interpolation << ", " << extrapolation);
    const auto block = make_builtin_block("Lookup2D", {{"row_breakpoints", kRowsText},
                                                       {"column_breakpoints", kColsText},
                                                       {"table", kTable2Text},
                                                       {"interpolation", interpolation},
                                                       {"extrapolation", extrapolation}});
    BlockHarness h(*block, {n, n});
    h.set_input(0, u1);
    h.set_input(1, u2);
    h.output();
    double worst = 0;
    for (int i = 0; i < n; ++i) {
      const double exact =
          hand_2d(kRows, kCols, kTable2, u1[i], u2[i], interpolation, extrapolation == "clip");
      INFO("u = (" << u1[i] << ", " << u2[i] << ")");
      CHECK(std::abs(h.value(0, i) - exact) <= 1e-13 * std::max(1.0, std::abs(exact)));
      worst = std::max(worst, std::abs(h.value(0, i) - exact));
    }
    WARN("Lookup2D " << interpolation << "/" << extrapolation << " at " << n
                     << " points: max |y - hand| = " << worst);
  }
  // The table itself at its breakpoints, and a scalar u2 expanding.
  const auto block = make_builtin_block(
      "Lookup2D",
      {{"row_breakpoints", kRowsText}, {"column_breakpoints", kColsText}, {"table", kTable2Text}});
  BlockHarness h(*block, {3, 1});
  h.set_input(0, {0, 1, 3});
  h.set_input(1, {2});
  h.output();
  CHECK(std::vector<double>{h.value(0, 0), h.value(0, 1), h.value(0, 2)} ==
        std::vector<double>{2, 15, 4});
}

TEST_CASE("Lookup2D: parameter errors", "[blocks][lookup]") {
  CHECK(error_of(R"(<block type="Lookup2D" name="m" row_breakpoints="0, 1, 2"/>)") ==
        "test.xml:3: error: block 'm' (Lookup2D): table is 2 x 2, but row_breakpoints has 3 "
        "values and column_breakpoints 2; give one row per row breakpoint, one column per "
        "column breakpoint");
  CHECK(error_of(R"(<block type="Lookup2D" name="m" table="1, 2, 3, 4"/>)") ==
        "test.xml:3: error: block 'm' (Lookup2D): table is 4 x 1, but row_breakpoints has 2 "
        "values and column_breakpoints 2; give one row per row breakpoint, one column per "
        "column breakpoint, rows separated by ';'");
  CHECK(error_of(R"(<block type="Lookup2D" name="m" column_breakpoints="1, 0"/>)") ==
        "test.xml:3: error: block 'm' (Lookup2D): column_breakpoints must be strictly "
        "increasing, but value 2 (0) is not above value 1 (1)");
  CHECK_THROWS_WITH(blocks::Lookup2D(Eigen::Vector2d(0, std::nan("")), Eigen::Vector2d(0, 1),
                                     Eigen::Matrix2d::Zero(), true, blocks::Interpolation::kLinear,
                                     blocks::Extrapolation::kClip),
                    "row_breakpoints has a value that is not finite (nan)");
  CHECK(
      error_of(
          R"(<block type="Lookup2D" name="m" interpolation="nearest" extrapolation="linear"/>)") ==
      "test.xml:3: error: block 'm' (Lookup2D): extrapolation 'linear' takes interpolation "
      "'linear': a nearest or flat table has no slope to extend; use extrapolation 'clip'");
}

TEST_CASE("Lookup2D: a Clock along the rows, nearest, integrated across the jumps",
          "[blocks][lookup][zc]") {
  // u1 = t over [0, 3.5], u2 = 0.9 (nearest column: 0, the second). Row jumps at 0.5 and 2.
  const std::string body = std::string(R"(<block type="Clock" name="t"/>
    <block type="Constant" name="c" value="0.9"/>
    <block type="Lookup2D" name="map" row_breakpoints=")") +
                           kRowsText + R"(" column_breakpoints=")" + kColsText + R"(" table=")" +
                           kTable2Text + R"(" interpolation="nearest"/>
    <block type="Integrator" name="area"/>
    <connect from="t" to="map.1"/><connect from="c" to="map.2"/><connect from="map" to="area"/>
    <log signal="area" name="area"/>)";
  const Table run = run_text(
      diagram(body, R"(<simulation stop="3.5" solver="dopri5" rtol="1e-10" atol="1e-12"/>)"));
  CHECK(run.summary.zero_crossings == 2);
  // Column 0 (u2 = 0.9 is nearer 0 than 2): 1 until 0.5, 12 until 2, then 0.
  const auto exact = [](double t) {
    return std::min(t, 0.5) * 1 + std::clamp(t - 0.5, 0.0, 1.5) * 12;
  };
  double worst = 0;
  const std::vector<double> time = run.times(), area = run.column("area");
  for (std::size_t i = 0; i < time.size(); ++i) {
    worst = std::max(worst, std::abs(area[i] - exact(time[i])));
  }
  WARN("Lookup2D nearest on a Clock: max |area - exact| = " << worst);
  CHECK(worst < 1e-12);
}
