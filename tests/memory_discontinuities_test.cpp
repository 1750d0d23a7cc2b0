// RateLimiter and Backlash (blocks/memory_discontinuities.h), by the block tests' template:
// ports and widths, feedthrough, outputs from one major step to the next, parameter errors
// pinned as text, and runs against exact answers in which the engine lands on each switch.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::string error_of(const std::string& body) {
  return compile_error(diagram(body));
}

void check_ports(const Block& b) {
  REQUIRE(b.inputs().size() == 1);
  CHECK(b.inputs()[0].name == "u");
  CHECK(b.inputs()[0].feedthrough == Feedthrough::kDirect);
  REQUIRE(b.outputs().size() == 1);
  CHECK(b.outputs()[0].name == "y");
  CHECK(b.outputs()[0].depends_on.on_direct_inputs());
  CHECK(b.sample_time().kind() == SampleTime::Kind::kInherited);
}

// The outputs at major steps (t, u), each followed by the update the engine makes after it.
std::vector<double> steps(Block& block, const std::vector<std::pair<double, double>>& inputs) {
  BlockHarness h(block, {1});
  h.initialize();
  std::vector<double> y;
  for (const auto& [t, u] : inputs) {
    h.set_input(0, {u});
    h.output(t);
    y.push_back(h.value(0));
    h.update(t);
  }
  return y;
}

const char* const kTight = R"(<simulation stop="STOP" solver="dopri5" rtol="1e-10" atol="1e-12"/>)";

std::string tight(const std::string& stop) {
  std::string s = kTight;
  s.replace(s.find("STOP"), 4, stop);
  return s;
}

}  // namespace

// --- RateLimiter -------------------------------------------------------------------------

TEST_CASE("RateLimiter: ports, feedthrough and outputs from step to step", "[blocks][memory]") {
  const auto r = make_builtin_block("RateLimiter", {{"rising", "0.5"}, {"falling", "-1"}});
  check_ports(*r);
  // u at the first step; then at most 0.5 up and 1 down per second since the last step.
  CHECK(steps(*r, {{0, 0}, {1, 5}, {2, 0.6}, {3, -10}, {3.5, -10}, {4, 0}}) ==
        std::vector<double>{0, 0.5, 0.6, -0.4, -0.9, -0.65});
  const Table t = run_text(diagram(R"(<block type="Constant" name="u" value="1, 2"/>
    <block type="RateLimiter" name="r" rising="1, 10"/><connect from="u" to="r"/>
    <log signal="r" name="y"/>)",
                                   R"(<simulation stop="0.1" step="0.1"/>)"));
  CHECK(t.header == std::vector<std::string>{"time", "y[0]", "y[1]"});
}

TEST_CASE("RateLimiter: parameter errors", "[blocks][memory][errors]") {
  CHECK(error_of(R"(<block type="RateLimiter" name="r" rising="-1"/>)") ==
        "test.xml:3: error: block 'r' (RateLimiter): rising (-1) must be at least 0: the fastest "
        "rate at which y may rise");
  CHECK(error_of(R"(<block type="RateLimiter" name="r" falling="0.5"/>)") ==
        "test.xml:3: error: block 'r' (RateLimiter): falling (0.5) must be at most 0: the "
        "fastest (negative) rate at which y may fall");
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2, 3"/>
<block type="RateLimiter" name="r" rising="1, 2"/><connect from="u" to="r"/>)") ==
        "test.xml:4: error: block 'r' (RateLimiter): input 'u' has width 3, but rising has 2 "
        "elements");
}

TEST_CASE("RateLimiter: ramps limited up and down, released where the input meets them",
          "[blocks][memory]") {
  // u = min(2t, 1) limited to 0.5/s rising: y = min(t/2, 1), released at t = 2 (located);
  // u = max(-4t, -1) limited to -0.25/s: y = max(-t/4, -1), released at t = 4. Integrated,
  // the areas to t = 5 are 1 + 3 and -(2 + 1), but for the first step (0, t1): a limit
  // starts at the major step that sees the rate exceeded, so through the first step y = u,
  // which adds (2 - 0.5) t1^2 / 2 and (-4 + 0.25) t1^2 / 2.
  const Table t = run_text(diagram(R"(<block type="Ramp" name="up" slope="2, -4"/>
    <block type="Saturation" name="cap" lower="-1" upper="1"/>
    <block type="RateLimiter" name="r" rising="0.5" falling="-0.25"/>
    <block type="Integrator" name="area"/>
    <connect from="up" to="cap"/><connect from="cap" to="r"/><connect from="r" to="area"/>
    <log signal="r" name="y"/><log signal="area" name="area"/>)",
                                   tight("5")));
  const std::vector<double> time = t.times(), up = t.column("y[0]"), down = t.column("y[1]");
  double error = 0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    error = std::max(error, std::abs(up[k] - std::min(time[k] / 2, 1.0)));
    error = std::max(error, std::abs(down[k] - std::max(-time[k] / 4, -1.0)));
  }
  INFO("error " << error);
  CHECK(error < 1e-12);
  const double t1 = time[1];
  CHECK(std::abs(t.column("area[0]").back() - (4 + 1.5 * t1 * t1 / 2)) < 1e-12);
  CHECK(std::abs(t.column("area[1]").back() - (-3 - 3.75 * t1 * t1 / 2)) < 1e-12);
  // The two releases and the Saturation's two corners, each located once.
  CHECK(t.summary.zero_crossings == 4);
}

// --- Backlash ----------------------------------------------------------------------------

TEST_CASE("Backlash: ports, feedthrough and outputs from step to step", "[blocks][memory]") {
  const auto b = make_builtin_block("Backlash", {{"width", "1"}, {"initial", "0"}});
  check_ports(*b);
  // Free within 0.5 of y, pushed beyond: up to 2, back to 1.8 (free), down to -1, up to 0.
  CHECK(steps(*b, {{0, 0.3}, {1, 2}, {2, 1.8}, {3, 1.2}, {4, -1}, {5, 0}}) ==
        std::vector<double>{0, 1.5, 1.5, 1.5, -0.5, -0.5});
  const auto wide = make_builtin_block("Backlash", {{"width", "1, 4"}, {"initial", "0, 1"}});
  BlockHarness h(*wide, {2});
  h.initialize();
  h.set_input(0, {1, 1});
  h.output();
  CHECK(h.value(0, 0) == 0.5);
  CHECK(h.value(0, 1) == 1);
}

TEST_CASE("Backlash: parameter errors", "[blocks][memory][errors]") {
  CHECK(error_of(R"(<block type="Backlash" name="b" width="-0.1"/>)") ==
        "test.xml:3: error: block 'b' (Backlash): width (-0.1) must be at least 0: the play "
        "between the two sides");
  CHECK(error_of(R"(<block type="Backlash" name="b" width="1, 2" initial="1, 2, 3"/>)") ==
        "test.xml:3: error: block 'b' (Backlash): width and initial: parameters have lengths 2 "
        "and 3; use one length, or scalars");
}

TEST_CASE("Backlash: a triangle wave through the play against the closed form",
          "[blocks][memory]") {
  // u, a triangle of amplitude 1 and period 4 (0 at t = 0, peaks at 1, 5, 9; troughs at 3,
  // 7), through a play of width 0.5 from y = 0: y = clamp(y at the last corner,
  // u - 0.25, u + 0.25), the corners being where u turns (located by the wave itself).
  const Table t = run_text(diagram(R"(<block type="SignalGenerator" name="u" waveform="triangle"
      frequency="0.25"/>
    <block type="Backlash" name="b" width="0.5"/><block type="Integrator" name="area"/>
    <connect from="u" to="b"/><connect from="b" to="area"/>
    <log signal="u" name="u"/><log signal="b" name="y"/><log signal="area" name="area"/>)",
                                   tight("10")));
  const auto triangle = [](double s) {  // 0 at 0, 1 at 1, -1 at 3, period 4
    const double p = s - 4 * std::floor(s / 4);
    return p <= 1 ? p : p <= 3 ? 2 - p : p - 4;
  };
  const auto exact = [&](double s) {
    double y = 0;
    for (double corner = 1; corner <= s; corner += 2) {
      y = std::clamp(y, triangle(corner) - 0.25, triangle(corner) + 0.25);
    }
    return std::clamp(y, triangle(s) - 0.25, triangle(s) + 0.25);
  };
  const std::vector<double> time = t.times(), y = t.column("y");
  double error = 0;
  for (std::size_t k = 0; k < time.size(); ++k)
    error = std::max(error, std::abs(y[k] - exact(time[k])));
  INFO("error " << error << " over " << time.size() << " steps");
  CHECK(error < 1e-12);
  // Between the steps too: y is piecewise linear between its engagements (0.25, then 0.5
  // after each corner: 1.5, 3.5, ...) and the corners, so the trapezoids over those are its
  // exact integral.
  const std::vector<double> knots{0, 0.25, 1, 1.5, 3, 3.5, 5, 5.5, 7, 7.5, 9, 9.5, 10};
  double area = 0;
  for (std::size_t k = 1; k < knots.size(); ++k) {
    area += (knots[k] - knots[k - 1]) * (exact(knots[k]) + exact(knots[k - 1])) / 2;
  }
  INFO("area error " << t.column("area").back() - area);
  CHECK(std::abs(t.column("area").back() - area) < 1e-10);
  // Six engagements located, beside the wave's five corners.
  CHECK(t.summary.zero_crossings == 11);
}
