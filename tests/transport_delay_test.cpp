// TransportDelay and VariableTransportDelay (blocks/transport_delay.h), by the block tests'
// template: ports and widths, feedthrough, outputs for a given history, parameter errors
// pinned as text, and runs against exact answers (a delayed first-order loop, a cubic,
// delays shorter than the step).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::string error_of(const std::string& body) {
  return compile_error(diagram(body));
}

// y = t^3 (a cubic through four samples is exact on it).
const char* const kCube = R"(<block type="Clock" name="t"/>
    <block type="Product" name="cube" ops="***"/>
    <connect from="t" to="cube.1"/><connect from="t" to="cube.2"/><connect from="t" to="cube.3"/>)";

}  // namespace

// --- TransportDelay ----------------------------------------------------------------------

TEST_CASE("TransportDelay: ports, feedthrough and a history's outputs", "[blocks][delay]") {
  const auto d = make_builtin_block("TransportDelay", {{"delay", "0.5"}, {"initial", "-1"}});
  REQUIRE(d->inputs().size() == 1);
  CHECK(d->inputs()[0].name == "u");
  CHECK(d->inputs()[0].feedthrough == Feedthrough::kNone);  // it breaks loops
  REQUIRE(d->outputs().size() == 1);
  CHECK(d->outputs()[0].name == "y");
  CHECK(d->sample_time() == SampleTime::continuous());

  // Samples of u = 2t at 0, 0.25, ..., 1.5: y(t) = u(t - 0.5), initial before 0.5.
  BlockHarness h(*d, {1});
  h.initialize();
  for (int k = 0; k <= 6; ++k) {
    const double t = 0.25 * k;
    h.set_input(0, {2 * t});
    h.output(t);
    if (t < 0.5) {
      CHECK(h.value(0) == -1);
    } else {
      CHECK(h.value(0) == Approx(2 * (t - 0.5)).margin(1e-15));
    }
    h.update(t);
  }
  // Between samples and past the newest (a stage inside the next step): the cubic.
  h.output(1.6);
  CHECK(h.value(0) == Approx(2.2).margin(1e-14));
  h.output(1.1);
  CHECK(h.value(0) == Approx(1.2).margin(1e-14));

  // Vector: as wide as u, or as a vector initial.
  const Table t = run_text(diagram(R"(<block type="Constant" name="u" value="1, 2"/>
    <block type="TransportDelay" name="d" delay="0.1" initial="7, 8"/>
    <connect from="u" to="d"/><log signal="d" name="y"/>)",
                                   R"(<simulation stop="0.2" step="0.05"/>)"));
  CHECK(t.header == std::vector<std::string>{"time", "y[0]", "y[1]"});
  CHECK(t.column("y[0]") == std::vector<double>{7, 7, 1, 1, 1});
  CHECK(t.column("y[1]") == std::vector<double>{8, 8, 2, 2, 2});
}

TEST_CASE("TransportDelay: parameter errors", "[blocks][delay][errors]") {
  CHECK(error_of(R"(<block type="TransportDelay" name="d" delay="0"/>)") ==
        "test.xml:3: error: block 'd' (TransportDelay): delay (0) must be positive and finite (a "
        "delay of 0 is the signal itself)");
  CHECK(error_of(R"(<block type="TransportDelay" name="d" buffer="2.5"/>)") ==
        "test.xml:3: error: block 'd' (TransportDelay): buffer (2.5) must be a whole number from "
        "4 to 4194304: the samples kept, one per major step");
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2, 3"/>
<block type="TransportDelay" name="d" initial="1, 2"/><connect from="u" to="d"/>)") ==
        "test.xml:4: error: block 'd' (TransportDelay): input 'u' has width 3, but initial has 2 "
        "elements");
  // A buffer too small for the steps one delay spans: a run-time error naming the block.
  const CompiledModel model = compile_text(diagram(R"(<block type="Sine" name="u"/>
    <block type="TransportDelay" name="d" delay="1" buffer="10"/><connect from="u" to="d"/>)",
                                                   R"(<simulation stop="2" step="0.01"/>)"));
  const SimulationError e = run_failure(model);
  CHECK(std::string(e.what()) ==
        "test.xml:4: error: block 'd' (TransportDelay, built-in) threw at t = "
        "0.10000000000000001: its buffer of 10 samples is full, holding 0.1 s of the 1 s it "
        "keeps: raise buffer, to about 104 at these steps");
}

TEST_CASE("TransportDelay: a first-order loop with dead time against the method of steps",
          "[blocks][delay]") {
  // y' = (u(t - 2) - y)/5, u = Kp (1 - y), y = 0 and u(t < 0) = 0 (initial). Solved interval
  // by interval: y = 0 on [0, 2]; Kp (1 - e^{-(t-2)/5}) on [2, 4]; on [4, 6], with
  // s = t - 4, a = Kp - Kp^2, b = Kp^2: a + (b/5) s e^{-s/5} + (y(4) - a) e^{-s/5}.
  const double kp = 0.5, tau = 5;
  const auto exact = [&](double t) {
    if (t <= 2) return 0.0;
    if (t <= 4) return kp * (1 - std::exp(-(t - 2) / tau));
    const double s = t - 4, a = kp - kp * kp, b = kp * kp;
    const double y4 = kp * (1 - std::exp(-2 / tau));
    return a + (b / tau) * s * std::exp(-s / tau) + (y4 - a) * std::exp(-s / tau);
  };
  const Table t = run_text(diagram(R"(<block type="Constant" name="r" value="1"/>
    <block type="Sum" name="e" signs="+-"/><block type="Gain" name="p" gain="0.5"/>
    <block type="TransportDelay" name="dead" delay="2"/>
    <block type="TransferFunction" name="plant" numerator="1" denominator="[5 1]"/>
    <connect from="r" to="e.1"/><connect from="plant" to="e.2"/><connect from="e" to="p"/>
    <connect from="p" to="dead"/><connect from="dead" to="plant"/><log signal="plant" name="y"/>)",
                                   R"(<simulation stop="6" solver="dopri5" rtol="1e-8"/>)"));
  const std::vector<double> time = t.times(), y = t.column("y");
  double error = 0;
  for (std::size_t k = 0; k < y.size(); ++k)
    error = std::max(error, std::abs(y[k] - exact(time[k])));
  INFO("error " << error);
  CHECK(error <= 1e-6);  // the issue's bound; measured 8.6e-9
  // The jump at 2 and the kink at 4 are major steps (located), so no cubic spans them.
  const auto has_step_at = [&](double at) {
    for (double s : time) {
      if (std::abs(s - at) < 1e-12) return true;
    }
    return false;
  };
  CHECK(has_step_at(2));
  CHECK(has_step_at(4));
}

TEST_CASE("TransportDelay: a cubic delayed exactly at any delay and step", "[blocks][delay]") {
  // Its samples interpolated by a cubic, a cubic input comes out as exact as rounding allows
  // once four samples precede (from the fourth step on; before, fewer give a lower degree).
  // A delay shorter than the step extrapolates along the last two samples: within the
  // remainder |(s - t_k-1)(s - t_k-2)| max|u''| / 2, u'' = 6t.
  for (const char* delay : {"0.0237", "0.003", "0.7"}) {
    for (const char* simulation : {R"(<simulation stop="2" step="0.01"/>)",
                                   R"(<simulation stop="2" step="0.013" solver="rk4"/>)"}) {
      INFO("delay " << delay << ", " << simulation);
      const Table t = run_text(diagram(std::string(kCube) + R"(
        <block type="TransportDelay" name="d" delay=")" +
                                           delay + R"("/>
        <connect from="cube" to="d"/><log signal="d" name="y"/>)",
                                       simulation));
      const double tau = std::stod(delay);
      const std::vector<double> time = t.times(), y = t.column("y");
      double error = 0;
      int over = 0;
      for (std::size_t k = 0; k < y.size(); ++k) {
        const double at = time[k] - tau;
        if (at < 0) {  // initial
          error = std::max(error, std::abs(y[k]));
          continue;
        }
        if (k < 4) continue;
        const double e = std::abs(y[k] - at * at * at);
        if (at > time[k - 1]) {  // extrapolated
          if (e > 3 * time[k] * std::abs((at - time[k - 1]) * (at - time[k - 2])) + 1e-12) ++over;
        } else {
          error = std::max(error, e);
        }
      }
      CHECK(over == 0);
      INFO("error " << error);
      CHECK(error < 1e-12);
    }
  }
}

TEST_CASE("TransportDelay: a delay shorter than the steps, in a loop, under dopri5",
          "[blocks][delay]") {
  // sin t delayed by 0.001 beside x' = sin t - x(t - 0.001). At each major step the delayed
  // time lies past the newest sample, so the line through the last two extrapolates: its
  // error is within the remainder |(s - t_k-1)(s - t_k-2)| / 2 (max |sin''| = 1), computed
  // here from the steps taken (the rows are the major steps, so the samples). With max_step
  // below the delay it interpolates instead, and is as exact as the solver.
  const std::string body = R"xml(<block type="Sine" name="s" frequency="1/(2*pi)"/>
    <block type="TransportDelay" name="d" delay="0.001"/>
    <block type="Integrator" name="x"/><block type="Sum" name="dx" signs="+-"/>
    <block type="TransportDelay" name="fed_back" delay="0.001"/>
    <connect from="s" to="d"/><connect from="s" to="dx.1"/><connect from="x" to="fed_back"/>
    <connect from="fed_back" to="dx.2"/><connect from="dx" to="x"/>
    <log signal="d" name="y"/><log signal="x" name="x"/>)xml";
  const Table t = run_text(
      diagram(body, R"(<simulation stop="10" solver="dopri5" rtol="1e-9" atol="1e-12"/>)"));
  const std::vector<double> time = t.times(), y = t.column("y");
  REQUIRE(y.size() > 8);
  CHECK(y.size() < 10000);  // steps longer than the delay
  int over = 0;
  double largest = 0;
  for (std::size_t k = 8; k < y.size(); ++k) {
    const double at = time[k] - 0.001;
    double remainder = 1.0 / 2;
    for (std::size_t i = k - 2; i < k; ++i) remainder *= std::abs(at - time[i]);
    const double error = std::abs(y[k] - std::sin(at));
    largest = std::max(largest, error);
    if (error > remainder + 1e-13) ++over;
  }
  INFO("largest error " << largest);
  CHECK(over == 0);
  CHECK(std::isfinite(t.column("x").back()));

  const Table fine = run_text(
      diagram(body, R"(<simulation stop="10" solver="dopri5" rtol="1e-9" max_step="0.0008"/>)"));
  double error = 0;
  const std::vector<double> fine_time = fine.times(), fine_y = fine.column("y");
  for (std::size_t k = 0; k < fine_y.size(); ++k) {
    if (fine_time[k] > 0.01) {
      error = std::max(error, std::abs(fine_y[k] - std::sin(fine_time[k] - 0.001)));
    }
  }
  INFO("error with max_step 0.0008: " << error);
  CHECK(error < 1e-10);
}

// --- VariableTransportDelay --------------------------------------------------------------

TEST_CASE("VariableTransportDelay: ports, feedthrough and errors", "[blocks][delay]") {
  const auto d = make_builtin_block("VariableTransportDelay", {{"maximum_delay", "2"}});
  REQUIRE(d->inputs().size() == 2);
  CHECK(d->inputs()[0].name == "u");
  CHECK(d->inputs()[0].feedthrough == Feedthrough::kNone);
  CHECK(d->inputs()[1].name == "d");
  CHECK(d->inputs()[1].feedthrough == Feedthrough::kDirect);  // the delay is read now
  REQUIRE(d->outputs().size() == 1);
  CHECK(d->outputs()[0].depends_on.on_direct_inputs());

  CHECK(error_of(R"(<block type="VariableTransportDelay" name="d" maximum_delay="-1"/>)") ==
        "test.xml:3: error: block 'd' (VariableTransportDelay): maximum_delay (-1) must be "
        "positive and finite");
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2"/>
<block type="VariableTransportDelay" name="d"/><connect from="u" to="d.1"/>
<connect from="u" to="d.2"/>)") ==
        "test.xml:4: error: width mismatch: input 'd' of block 'd' (VariableTransportDelay) "
        "takes width 1, but output 'y' of block 'u' (Constant) has width 2");
}

TEST_CASE("VariableTransportDelay: a cubic through a growing and a clamped delay",
          "[blocks][delay]") {
  // d(t) = 0.1 t + 0.05 (clamped to maximum_delay = 0.15 from t = 1 on): y = (t - d)^3 once
  // t - d reaches 0, initial (-3) before; exact, as the cubic is.
  const Table t = run_text(diagram(std::string(kCube) + R"(
    <block type="Ramp" name="delay" slope="0.1" initial="0.05"/>
    <block type="VariableTransportDelay" name="d" maximum_delay="0.15" initial="-3"/>
    <connect from="cube" to="d.1"/><connect from="delay" to="d.2"/><log signal="d" name="y"/>)",
                                   R"(<simulation stop="3" step="0.01"/>)"));
  const std::vector<double> time = t.times(), y = t.column("y");
  double error = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double delay = std::min(0.1 * time[k] + 0.05, 0.15);
    const double at = time[k] - delay;
    error = std::max(error, std::abs(y[k] - (at < 0 ? -3 : at * at * at)));
  }
  INFO("error " << error);
  CHECK(error < 1e-12);
}

TEST_CASE("TransportDelay: a jump after the start is kept apart and located", "[blocks][delay]") {
  // A Step at 1 through a delay of 1.5 into an Integrator: y = 0 until 2.5, 1 after, and
  // the area to 4 is 1.5. The history is sampled sparsely (nothing else asks for steps), so
  // a cubic spanning the jump would ring; the jump is marked where the Step's switch was
  // located, and y's jump at 2.5 is located in turn.
  const Table t = run_text(diagram(R"(<block type="Step" name="r" time="1"/>
    <block type="TransportDelay" name="d" delay="1.5"/><block type="Integrator" name="area"/>
    <connect from="r" to="d"/><connect from="d" to="area"/>
    <log signal="d" name="y"/><log signal="area" name="area"/>)",
                                   R"(<simulation stop="4" solver="dopri5" rtol="1e-10"/>)"));
  const std::vector<double> time = t.times(), y = t.column("y");
  for (std::size_t k = 0; k < y.size(); ++k) CHECK(y[k] == (time[k] <= 2.5 ? 0 : 1));
  CHECK(std::abs(t.column("area").back() - 1.5) < 1e-12);

  // A ramp, its history as sparse: the marks of the start's passages leave it one cubic.
  const Table ramp = run_text(diagram(R"(<block type="Ramp" name="r"/>
    <block type="TransportDelay" name="d" delay="1.5"/><block type="Integrator" name="area"/>
    <connect from="r" to="d"/><connect from="d" to="area"/><log signal="area" name="area"/>)",
                                      R"(<simulation stop="4" solver="dopri5" rtol="1e-10"/>)"));
  CHECK(std::abs(ramp.column("area").back() - 2.5 * 2.5 / 2) < 1e-12);
}

TEST_CASE("TransportDelay: a PI loop with dead time and a setpoint step against the closed form",
          "[blocks][delay]") {
  // y' = (2 u(t - 1.5) - y) / 4, u = 0.5 e + 0.2 integral of e, e = 1 - y from t = 1. Until 2.5
  // nothing has come through: y = 0, u = 0.5 + 0.2 (t - 1); on [2.5, 4] the loop is still
  // open, and with s = t - 2.5, y = 0.4 s - 0.6 + 0.6 exp(-s/4).
  const Table t =
      run_text(diagram(R"(<block type="Step" name="r" time="1"/>
    <block type="Sum" name="e" signs="+-"/><block type="PID" name="pi" P="0.5" I="0.2"/>
    <block type="TransportDelay" name="dead" delay="1.5"/>
    <block type="TransferFunction" name="plant" numerator="2" denominator="[4 1]"/>
    <connect from="r" to="e.1"/><connect from="plant" to="e.2"/><connect from="e" to="pi"/>
    <connect from="pi" to="dead"/><connect from="dead" to="plant"/><log signal="plant" name="y"/>)",
                       R"(<simulation stop="4" solver="dopri5" rtol="1e-10" atol="1e-12"/>)"));
  const std::vector<double> time = t.times(), y = t.column("y");
  double error = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double s = time[k] - 2.5;
    error = std::max(error, std::abs(y[k] - (s <= 0 ? 0 : 0.4 * s - 0.6 + 0.6 * std::exp(-s / 4))));
  }
  INFO("error " << error);
  CHECK(error < 1e-9);  // measured 2.3e-13
}

TEST_CASE("TransportDelay: stable under fixed steps longer than the delay, and left limits",
          "[blocks][delay]") {
  // x' = -10 x(t - 0.001) under rk4 steps of 0.1: what lies past the newest sample is a line
  // through the last two (a cubic's extrapolation made this loop diverge to 1e60).
  const Table t = run_text(diagram(R"(<block type="Integrator" name="x" initial="1"/>
    <block type="TransportDelay" name="d" delay="0.001" initial="1"/>
    <block type="Gain" name="g" gain="-10"/>
    <connect from="x" to="d"/><connect from="d" to="g"/><connect from="g" to="x"/>
    <log signal="x" name="x"/>)",
                                   R"(<simulation stop="20" solver="rk4" step="0.1"/>)"));
  CHECK(std::abs(t.column("x").back()) < 1e-30);
  // A solver stage exactly at t0 + delay sees the left limit, initial, as a Step's: the
  // area of 1 delayed by 1 to t = 2 is 1 under every fixed-step solver.
  for (const char* solver : {"euler", "heun", "rk4"}) {
    INFO(solver);
    const Table area = run_text(
        diagram(R"(<block type="Constant" name="one" value="1"/>
      <block type="TransportDelay" name="d" delay="1"/><block type="Integrator" name="x"/>
      <connect from="one" to="d"/><connect from="d" to="x"/><log signal="x" name="x"/>)",
                std::string(R"(<simulation stop="2" step="0.1" solver=")") + solver + R"("/>)"));
    CHECK(std::abs(area.column("x").back() - 1) < 1e-12);
  }
}

TEST_CASE("VariableTransportDelay: a sine through a growing delay, its history resolved",
          "[blocks][delay]") {
  // y = sin(pi (t - d)), d = 1 + t/2: 0 until t = 2, then sin(pi (t/2 - 1)), whose area to 8
  // is 4/pi. Nothing but the delay asks for steps: its integral of u, a state, makes the
  // solver resolve u (without it, steps of 1.6 s left the history three samples a period).
  const Table t =
      run_text(diagram(R"(<block type="Sine" name="u" frequency="0.5"/>
    <block type="Ramp" name="d" slope="0.5" initial="1"/>
    <block type="VariableTransportDelay" name="vtd"/><block type="Integrator" name="area"/>
    <connect from="u" to="vtd.u"/><connect from="d" to="vtd.d"/><connect from="vtd" to="area"/>
    <log signal="area" name="area"/>)",
                       R"(<simulation stop="8" solver="dopri5" rtol="1e-10" atol="1e-12"/>)"));
  const double error = std::abs(t.column("area").back() - 4 / std::numbers::pi);
  INFO("error " << error);
  CHECK(error < 1e-7);  // measured 1.2e-8
}
