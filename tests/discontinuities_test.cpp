// The discontinuous blocks (blocks/discontinuities.h), each by the same template: ports and
// widths, feedthrough, outputs for given inputs and modes, parameter errors, and a run
// against an exact answer in which the engine must land on every switch.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "blockflow/expression.h"
#include "library.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

constexpr double kPi = std::numbers::pi;

// The block's outputs, one major step after another, for each input in turn (its modes kept
// from one to the next, as the engine keeps them).
std::vector<std::vector<double>> outputs_for(Block& block, const std::vector<int>& widths,
                                             const std::vector<std::vector<double>>& inputs) {
  BlockHarness h(block, widths);
  std::vector<std::vector<double>> out;
  for (const std::vector<double>& u : inputs) {
    std::size_t from = 0;
    for (std::size_t p = 0; p < widths.size(); ++p) {
      h.set_input(static_cast<int>(p),
                  std::vector<double>(u.begin() + static_cast<long>(from),
                                      u.begin() + static_cast<long>(from) + widths[p]));
      from += static_cast<std::size_t>(widths[p]);
    }
    h.output();
    std::vector<double> y;
    for (std::size_t i = from; i < h.signals.size(); ++i) y.push_back(h.signals[i]);
    out.push_back(y);
  }
  return out;
}

// The header of a one-row run of `body` (its blocks driven by constants).
std::vector<std::string> header_of(const std::string& body) {
  return run_text(diagram(body, R"(<simulation stop="0" step="1"/>)")).header;
}

std::string error_of(const std::string& body) {
  return compile_error(diagram(body));
}

// An error-controlled run, tight enough that the switch times come out to 1e-9 s.
const char* const kTight = R"(solver="dopri5" rtol="1e-10" atol="1e-12")";

std::string tight(const std::string& stop) {
  return std::string(R"(<simulation stop=")") + stop + "\" " + kTight + "/>";
}

// The times of the rows where `column` changes value: the engine ends a step just past each
// located switch, so these are the switch times.
std::vector<double> change_times(const Table& t, const std::string& column) {
  const std::vector<double> time = t.times(), v = t.column(column);
  std::vector<double> changes;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i] != v[i - 1]) changes.push_back(time[i]);
  }
  return changes;
}

void check_feedthrough(const Block& b) {
  REQUIRE(b.inputs().size() >= 1);
  for (const PortDeclaration& in : b.inputs()) CHECK(in.feedthrough == Feedthrough::kDirect);
  REQUIRE(b.outputs().size() == 1);
  CHECK(b.outputs()[0].depends_on.on_direct_inputs());
  CHECK(b.outputs()[0].state == kNotState);
  CHECK(b.sample_time().kind() == SampleTime::Kind::kInherited);
}

}  // namespace

// --- DeadZone ----------------------------------------------------------------------------

TEST_CASE("DeadZone: ports, feedthrough, outputs element-wise", "[blocks][discontinuities]") {
  const auto dz = make_builtin_block("DeadZone", {{"lower", "-0.5"}, {"upper", "1"}});
  check_feedthrough(*dz);
  CHECK(dz->inputs()[0].name == "u");
  CHECK(dz->outputs()[0].name == "y");
  CHECK(outputs_for(*dz, {6}, {{-2, -0.5, 0, 0.7, 1, 3}}) ==
        std::vector<std::vector<double>>{{-1.5, 0, 0, 0, 0, 2}});
  // Limits per element.
  const auto per = make_builtin_block("DeadZone", {{"lower", "-1, 0"}, {"upper", "1, 0"}});
  CHECK(outputs_for(*per, {2}, {{2, -3}}) == std::vector<std::vector<double>>{{1, -3}});
  CHECK(header_of(R"(<block type="Constant" name="u" value="1, 2, 3"/>
    <block type="DeadZone" name="d"/><connect from="u" to="d"/><log signal="d" name="y"/>)") ==
        std::vector<std::string>{"time", "y[0]", "y[1]", "y[2]"});
}

TEST_CASE("DeadZone: parameter errors", "[blocks][discontinuities][errors]") {
  CHECK(error_of(R"(<block type="DeadZone" name="d" lower="1" upper="0"/>)") ==
        "test.xml:3: error: block 'd' (DeadZone): lower (1) is above upper (0)");
  CHECK(error_of(R"(<block type="DeadZone" name="d" lower="-1, 2" upper="1"/>)") ==
        "test.xml:3: error: block 'd' (DeadZone): lower (2) is above upper (1)");
  CHECK(error_of(R"(<block type="DeadZone" name="d" lower=""/>)") ==
        "test.xml:3: error: block 'd' (DeadZone): lower is empty; give one value, or one per "
        "element");
  CHECK(error_of(R"(<block type="DeadZone" name="d" lower="-1, -2" upper="1, 2, 3"/>)") ==
        "test.xml:3: error: block 'd' (DeadZone): lower and upper: parameters have lengths 2 "
        "and 3; use one length, or scalars");
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2, 3"/>
<block type="DeadZone" name="d" lower="-1, -2"/><connect from="u" to="d"/>)") ==
        "test.xml:4: error: block 'd' (DeadZone): input 'u' has width 3, but lower has 2 "
        "elements");
}

TEST_CASE("DeadZone: a sine through it, integrated, against the closed form",
          "[blocks][discontinuities]") {
  // ∫ over one period of the part of sin 2πt above c (0 < c < 1), less c: the lobe's area.
  const auto lobe = [](double c) {
    return std::sqrt(1 - c * c) / kPi - c * (0.5 - std::asin(c) / kPi);
  };
  const Table t = run_text(diagram(R"(
    <block type="Sine" name="w"/>
    <block type="DeadZone" name="d" lower="-0.25" upper="0.5"/>
    <block type="Integrator" name="x"/>
    <connect from="w" to="d"/><connect from="d" to="x"/>
    <log signal="x" name="x"/>)",
                                   tight("1")));
  const double exact = lobe(0.5) - lobe(0.25);
  INFO("error " << t.column("x").back() - exact);
  CHECK(std::abs(t.column("x").back() - exact) < 1e-10);
  // sin 2πt crosses 0.5 twice and -0.25 twice: each a switch, each located once.
  CHECK(t.summary.zero_crossings == 4);
}

// --- Relay -------------------------------------------------------------------------------

TEST_CASE("Relay: ports, feedthrough, hysteresis from step to step", "[blocks][discontinuities]") {
  const auto relay = make_builtin_block(
      "Relay",
      {{"on_threshold", "1"}, {"off_threshold", "-1"}, {"on_value", "5"}, {"off_value", "-5"}});
  check_feedthrough(*relay);
  // Starts off (the default) inside the band; on at 1, stays on down to -1, off there.
  CHECK(outputs_for(*relay, {1}, {{0}, {0.99}, {1}, {0}, {-0.99}, {-1}, {0}, {0.5}, {7}}) ==
        std::vector<std::vector<double>>{{-5}, {-5}, {5}, {5}, {5}, {-5}, {-5}, {-5}, {5}});
  // initial="on" (or 1): on inside the band until the input falls to off_threshold.
  for (const char* on : {"on", "1"}) {
    const auto r = make_builtin_block(
        "Relay", {{"on_threshold", "1"}, {"off_threshold", "-1"}, {"initial", on}});
    CHECK(outputs_for(*r, {1}, {{0}, {-1}, {0}}) ==
          std::vector<std::vector<double>>{{1}, {0}, {0}});
  }
  const auto r0 = make_builtin_block("Relay", {{"on_threshold", "1"}, {"initial", "0"}});
  CHECK(outputs_for(*r0, {1}, {{0.5}}) == std::vector<std::vector<double>>{{0}});
  // Equal thresholds: a switch at that value, on there.
  const auto edge = make_builtin_block("Relay");
  CHECK(outputs_for(*edge, {1}, {{0}, {-1e-300}, {1e-300}}) ==
        std::vector<std::vector<double>>{{1}, {0}, {1}});
  // Element-wise, each element its own state and parameters.
  const auto two = make_builtin_block(
      "Relay", {{"on_threshold", "1, 10"}, {"off_threshold", "0"}, {"on_value", "1, 2"}});
  CHECK(outputs_for(*two, {2}, {{5, 5}, {0.5, 0.5}}) ==
        std::vector<std::vector<double>>{{1, 0}, {1, 0}});
  CHECK(header_of(R"(<block type="Constant" name="u" value="1, 2"/>
    <block type="Relay" name="r"/><connect from="u" to="r"/><log signal="r" name="y"/>)") ==
        std::vector<std::string>{"time", "y[0]", "y[1]"});
}

TEST_CASE("Relay: parameter errors", "[blocks][discontinuities][errors]") {
  CHECK(error_of(R"(<block type="Relay" name="r" on_threshold="1" off_threshold="2"/>)") ==
        "test.xml:3: error: block 'r' (Relay): off_threshold (2) is above on_threshold (1)");
  CHECK(error_of(R"(<block type="Relay" name="r" initial="offf"/>)") ==
        "test.xml:3: error: block 'r' (Relay): initial must be 'off' or 'on' (or '0', '1'), not "
        "'offf'; did you mean 'off'?");
  CHECK(error_of(R"(<block type="Relay" name="r" initial="true"/>)") ==
        "test.xml:3: error: block 'r' (Relay): initial must be 'off' or 'on' (or '0', '1'), not "
        "'true'");
  CHECK(error_of(R"(<block type="Relay" name="r" on_value="1, 2" off_value="1, 2, 3"/>)") ==
        "test.xml:3: error: block 'r' (Relay): on_threshold, off_threshold, on_value and "
        "off_value: parameters have lengths 2 and 3; use one length, or scalars");
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2, 3"/>
<block type="Relay" name="r" on_value="1, 2"/><connect from="u" to="r"/>)") ==
        "test.xml:4: error: block 'r' (Relay): input 'u' has width 3, but on_value has 2 "
        "elements");
}

TEST_CASE("Relay: a thermostat switches at the closed-form times", "[blocks][discontinuities]") {
  // A room, T' = (Ta - T)/tau + (P/C)·heater, Ta = 10, tau = 2, P/C = 10: heated, it heads
  // for 30, unheated for 10. The heater is on at T <= 19 and off at T >= 21: the relay sees
  // -T (on at -T >= -19, off at -T <= -21). From T(0) = 20, heater on: it reaches 21 after
  // tau·ln(10/9), then each half-cycle between 21 and 19 takes tau·ln(11/9), heated or not.
  const Table t = run_text(diagram(R"(
    <block type="Integrator" name="T" initial="20"/>
    <block type="Gain" name="minus" gain="-1"/>
    <block type="Relay" name="heater" on_threshold="-19" off_threshold="-21" initial="on"/>
    <block type="Constant" name="Ta" value="10"/>
    <block type="Sum" name="loss" signs="+-"/>
    <block type="Gain" name="per_tau" gain="1/2"/>
    <block type="Gain" name="power" gain="10"/>
    <block type="Sum" name="dT" signs="++"/>
    <connect from="T" to="minus"/><connect from="minus" to="heater"/>
    <connect from="heater" to="power"/><connect from="power" to="dT.2"/>
    <connect from="Ta" to="loss.1"/><connect from="T" to="loss.2"/>
    <connect from="loss" to="per_tau"/><connect from="per_tau" to="dT.1"/>
    <connect from="dT" to="T"/>
    <log signal="T" name="T"/><log signal="heater" name="heater"/>)",
                                   tight("5")));
  const double first = 2 * std::log(10.0 / 9), half = 2 * std::log(11.0 / 9);
  std::vector<double> exact;
  for (double s = first; s < 5; s += half) exact.push_back(s);
  REQUIRE(exact.size() == 12);
  const std::vector<double> switches = change_times(t, "heater");
  REQUIRE(switches.size() == exact.size());
  double worst = 0;
  for (std::size_t k = 0; k < exact.size(); ++k) {
    worst = std::max(worst, std::abs(switches[k] - exact[k]));
  }
  INFO("worst switch time error " << worst << " s");
  CHECK(worst < 1e-9);
  // Off at 21, on at 19, alternately, starting on.
  const std::vector<double> heater = t.column("heater"), T = t.column("T"), time = t.times();
  CHECK(heater.front() == 1);
  for (std::size_t i = 1; i < heater.size(); ++i) {
    if (heater[i] == heater[i - 1]) continue;
    CHECK(T[i] == Approx(heater[i] == 0 ? 21 : 19).margin(1e-8));
  }
  // One located crossing per switch: the threshold the relay is not waiting for ends no step.
  CHECK(t.summary.zero_crossings == 12);
}

TEST_CASE("Relay: a sine through it only ends steps where it switches",
          "[blocks][discontinuities]") {
  // sin 2πt: on at 0.5 (t = 1/12), off at -0.5 (t = 7/12); it also crosses 0.5 falling and
  // -0.5 rising, where the relay does not switch.
  const Table t = run_text(diagram(R"(
    <block type="Sine" name="w"/>
    <block type="Relay" name="r" on_threshold="0.5" off_threshold="-0.5" on_value="3"
           off_value="-1"/>
    <block type="Integrator" name="x"/>
    <connect from="w" to="r"/><connect from="r" to="x"/>
    <log signal="x" name="x"/><log signal="r" name="r"/>)",
                                   tight("1")));
  const double exact = 3 * (7.0 / 12 - 1.0 / 12) - 1 * (1.0 / 12 + 5.0 / 12);
  INFO("error " << t.column("x").back() - exact);
  CHECK(std::abs(t.column("x").back() - exact) < 1e-10);
  const std::vector<double> switches = change_times(t, "r");
  REQUIRE(switches.size() == 2);
  CHECK(std::abs(switches[0] - 1.0 / 12) < 1e-12);
  CHECK(std::abs(switches[1] - 7.0 / 12) < 1e-12);
  CHECK(t.summary.zero_crossings == 2);
}

// --- Quantizer ---------------------------------------------------------------------------

TEST_CASE("Quantizer: ports, feedthrough, outputs element-wise", "[blocks][discontinuities]") {
  const auto q = make_builtin_block("Quantizer", {{"interval", "0.5"}});
  check_feedthrough(*q);
  // Halves round away from zero (MATLAB's round); no negative zero.
  const auto y = outputs_for(*q, {7}, {{0.24, 0.25, -0.25, -0.1, 1.3, -1.3, 2}});
  CHECK(y == std::vector<std::vector<double>>{{0, 0.5, -0.5, 0, 1.5, -1.5, 2}});
  CHECK(!std::signbit(y[0][3]));
  CHECK(header_of(R"(<block type="Constant" name="u" value="1, 2"/>
    <block type="Quantizer" name="q"/><connect from="u" to="q"/><log signal="q" name="y"/>)") ==
        std::vector<std::string>{"time", "y[0]", "y[1]"});
}

TEST_CASE("Quantizer: parameter errors", "[blocks][discontinuities][errors]") {
  CHECK(error_of(R"(<block type="Quantizer" name="q" interval="0"/>)") ==
        "test.xml:3: error: block 'q' (Quantizer): interval must be positive and finite (got 0)");
  CHECK(error_of(R"(<block type="Quantizer" name="q" interval="-0.1"/>)") ==
        "test.xml:3: error: block 'q' (Quantizer): interval must be positive and finite (got "
        "-0.1)");
}

TEST_CASE("Quantizer: a ramp and a sine through it, integrated, against the closed form",
          "[blocks][discontinuities]") {
  // u = t, interval 0.3: levels 0, 0.3, 0.6, 0.9 from t = 0, 0.15, 0.45, 0.75.
  const Table ramp = run_text(diagram(R"(
    <block type="Clock" name="t"/>
    <block type="Quantizer" name="q" interval="0.3"/>
    <block type="Integrator" name="x"/>
    <connect from="t" to="q"/><connect from="q" to="x"/>
    <log signal="x" name="x"/><log signal="q" name="q"/>)",
                                      tight("1")));
  const double exact = 0.3 * 0.3 + 0.6 * 0.3 + 0.9 * 0.25;
  INFO("ramp error " << ramp.column("x").back() - exact);
  CHECK(std::abs(ramp.column("x").back() - exact) < 1e-12);
  const std::vector<double> switches = change_times(ramp, "q");
  REQUIRE(switches.size() == 3);
  CHECK(std::abs(switches[0] - 0.15) < 1e-12);
  CHECK(std::abs(switches[1] - 0.45) < 1e-12);
  CHECK(std::abs(switches[2] - 0.75) < 1e-12);
  CHECK(ramp.summary.zero_crossings == 3);

  // u = sin 2πt + 0.2, interval 0.5, over [0, 1/2]: level 0 until u rises to 0.25 (at s1,
  // sin 2πt = 0.05), 0.5 until 0.75 (s2, sin 2πt = 0.55), 1 (u peaks at 1.2 < 1.25) until
  // it falls back to 0.75 at 1/2 - s2, 0.5 until 0.25 at 1/2 - s1, then 0 (u(1/2) = 0.2).
  const Table wave = run_text(diagram(R"(
    <block type="Sine" name="w" bias="0.2"/>
    <block type="Quantizer" name="q" interval="0.5"/>
    <block type="Integrator" name="x"/>
    <connect from="w" to="q"/><connect from="q" to="x"/>
    <log signal="x" name="x"/>)",
                                      tight("0.5")));
  const double s1 = std::asin(0.05) / (2 * kPi), s2 = std::asin(0.55) / (2 * kPi);
  const double wave_exact = 0.5 * 2 * (s2 - s1) + 1 * (0.5 - 2 * s2);
  INFO("sine error " << wave.column("x").back() - wave_exact);
  CHECK(std::abs(wave.column("x").back() - wave_exact) < 1e-10);
  CHECK(wave.summary.zero_crossings == 4);
}

// --- CoulombViscousFriction --------------------------------------------------------------

TEST_CASE("CoulombViscousFriction: ports, feedthrough, outputs element-wise",
          "[blocks][discontinuities]") {
  const auto f =
      make_builtin_block("CoulombViscousFriction", {{"coulomb", "0.5"}, {"viscous", "2"}});
  check_feedthrough(*f);
  const auto y = outputs_for(*f, {4}, {{-2, 0, -0.0, 3}});
  CHECK(y == std::vector<std::vector<double>>{{-4.5, 0, 0, 6.5}});
  CHECK(!std::signbit(y[0][2]));
  // Vector parameters widen a scalar input, as Simulink's (its default offset is a vector).
  CHECK(header_of(R"(<block type="Constant" name="u" value="-1"/>
    <block type="CoulombViscousFriction" name="f" coulomb="1, 2, 3"/>
    <connect from="u" to="f"/><log signal="f" name="y"/>)") ==
        std::vector<std::string>{"time", "y[0]", "y[1]", "y[2]"});
  const auto wide =
      make_builtin_block("CoulombViscousFriction", {{"coulomb", "1, 2, 3"}, {"viscous", "0"}});
  CHECK(outputs_for(*wide, {1}, {{-1}}) == std::vector<std::vector<double>>{{-1, -2, -3}});
}

TEST_CASE("CoulombViscousFriction: parameter errors", "[blocks][discontinuities][errors]") {
  CHECK(
      error_of(
          R"(<block type="CoulombViscousFriction" name="f" coulomb="1, 2" viscous="1, 2, 3"/>)") ==
      "test.xml:3: error: block 'f' (CoulombViscousFriction): coulomb and viscous: "
      "parameters have lengths 2 and 3; use one length, or scalars");
  CHECK(error_of(R"(<block type="CoulombViscousFriction" name="f" viscous=""/>)") ==
        "test.xml:3: error: block 'f' (CoulombViscousFriction): viscous is empty; give one "
        "value, or one per element");
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2"/>
<block type="CoulombViscousFriction" name="f" coulomb="1, 2, 3"/><connect from="u" to="f"/>)") ==
        "test.xml:4: error: block 'f' (CoulombViscousFriction): input 'u' has width 2, but the "
        "parameters have 3 elements");
}

TEST_CASE("CoulombViscousFriction: a sine through it, integrated, against the closed form",
          "[blocks][discontinuities]") {
  // u = sin(2πt + 0.3) over [0, 3/4]: positive until t1 = (π - 0.3)/2π, negative after.
  // ∫ 2u = (cos 0.3 - sin 0.3)/π, ∫ 0.5·sign(u) = 0.5·(t1 - (3/4 - t1)).
  const Table t = run_text(diagram(R"(
    <block type="Sine" name="v" phase="0.3"/>
    <block type="CoulombViscousFriction" name="f" coulomb="0.5" viscous="2"/>
    <block type="Integrator" name="x"/>
    <connect from="v" to="f"/><connect from="f" to="x"/>
    <log signal="x" name="x"/><log signal="f" name="f"/>)",
                                   tight("0.75")));
  const double t1 = (kPi - 0.3) / (2 * kPi);
  const double exact = (std::cos(0.3) - std::sin(0.3)) / kPi + 0.5 * (2 * t1 - 0.75);
  INFO("error " << t.column("x").back() - exact);
  CHECK(std::abs(t.column("x").back() - exact) < 1e-10);
  CHECK(t.summary.zero_crossings == 1);
  const std::vector<double> f = t.column("f"), time = t.times();
  // The step ends just past the reversal, where the friction jumps from +0.5 to -0.5.
  for (std::size_t i = 1; i < f.size(); ++i) {
    if (f[i - 1] > 0.25 && f[i] < -0.25) CHECK(std::abs(time[i] - t1) < 1e-12);
  }
}

// --- MinMax ------------------------------------------------------------------------------

TEST_CASE("MinMax: ports, feedthrough, outputs", "[blocks][discontinuities]") {
  const auto one = make_builtin_block("MinMax");
  check_feedthrough(*one);
  REQUIRE(one->inputs().size() == 1);
  CHECK(one->inputs()[0].name == "1");
  // One input: over its elements, a scalar.
  CHECK(outputs_for(*one, {4}, {{3, -1, 2, -1}}) == std::vector<std::vector<double>>{{-1}});
  const auto max3 = make_builtin_block("MinMax", {{"function", "max"}, {"inputs", "3"}});
  check_feedthrough(*max3);
  REQUIRE(max3->inputs().size() == 3);
  CHECK(max3->inputs()[2].name == "3");
  // Element-wise over three inputs, the scalar one expanded.
  CHECK(outputs_for(*max3, {2, 1, 2}, {{1, 5, 2, 0, 7}}) ==
        std::vector<std::vector<double>>{{2, 7}});
  CHECK(header_of(R"(<block type="Constant" name="a" value="1, 2, 3"/>
    <block type="Constant" name="b" value="2"/>
    <block type="MinMax" name="m" inputs="2"/><block type="MinMax" name="all"/>
    <connect from="a" to="m.1"/><connect from="b" to="m.2"/><connect from="a" to="all"/>
    <log signal="m" name="m"/><log signal="all" name="all"/>)") ==
        std::vector<std::string>{"time", "m[0]", "m[1]", "m[2]", "all"});
}

TEST_CASE("MinMax: parameter errors", "[blocks][discontinuities][errors]") {
  CHECK(error_of(R"(<block type="MinMax" name="m" function="mn"/>)") ==
        "test.xml:3: error: block 'm' (MinMax): function must be 'min' or 'max', not 'mn'; did "
        "you mean 'min'?");
  CHECK(error_of(R"(<block type="MinMax" name="m" function="mean"/>)") ==
        "test.xml:3: error: block 'm' (MinMax): function must be 'min' or 'max', not 'mean'");
  CHECK(error_of(R"(<block type="MinMax" name="m" inputs="0"/>)") ==
        "test.xml:3: error: block 'm' (MinMax): inputs must be a whole number from 1 to 65536 "
        "(got 0)");
  CHECK(error_of(R"(<block type="MinMax" name="m" inputs="2.5"/>)") ==
        "test.xml:3: error: block 'm' (MinMax): inputs must be a whole number from 1 to 65536 "
        "(got 2.5)");
  CHECK(error_of(R"(<block type="Constant" name="a" value="1, 2"/>
<block type="Constant" name="b" value="1, 2, 3"/>
<block type="MinMax" name="m" inputs="2"/><connect from="a" to="m.1"/><connect from="b" to="m.2"/>)") ==
        "test.xml:5: error: block 'm' (MinMax): input '1' has width 2, expected 3 or 1");
}

TEST_CASE("MinMax: the min and max of two sines, integrated, against the closed form",
          "[blocks][discontinuities]") {
  // sin and cos of 2πt cross at t = 1/8 and 5/8; min(sin, cos) = (sin + cos)/2 - |sin - cos|/2,
  // whose integral over a period is -√2/π, and max's +√2/π. The max is taken over the
  // elements of one vector, the min over two inputs.
  const Table t = run_text(diagram(R"(
    <block type="Sine" name="s"/>
    <block type="Sine" name="c" phase="pi/2"/>
    <block type="MinMax" name="lo" inputs="2"/>
    <block type="Mux" name="both"/>
    <block type="MinMax" name="hi" function="max"/>
    <block type="Integrator" name="x"/><block type="Integrator" name="z"/>
    <connect from="s" to="lo.1"/><connect from="c" to="lo.2"/>
    <connect from="s" to="both.1"/><connect from="c" to="both.2"/><connect from="both" to="hi"/>
    <connect from="lo" to="x"/><connect from="hi" to="z"/>
    <log signal="x" name="x"/><log signal="z" name="z"/><log signal="lo" name="lo"/>)",
                                   tight("1")));
  const double exact = std::sqrt(2.0) / kPi;
  INFO("min error " << t.column("x").back() + exact << ", max error "
                    << t.column("z").back() - exact);
  CHECK(std::abs(t.column("x").back() + exact) < 1e-10);
  CHECK(std::abs(t.column("z").back() - exact) < 1e-10);
  // Two blocks, two switches each, at the same times: one located crossing each time.
  CHECK(t.summary.zero_crossings == 2);
}
