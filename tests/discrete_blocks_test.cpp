// The discrete blocks beside UnitDelay (blocks/discrete.h): DiscreteIntegrator,
// DiscreteDerivative, Memory and TappedDelay, each tested for its ports and widths, its
// feedthrough, its outputs for given inputs and state, its parameter errors, and a run
// against a recurrence computed here by hand.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "discrete.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::string error_of(const std::string& body) {
  return compile_error(diagram(body));
}

// `block` (named "b") fed back negatively around a Sum: a loop exactly when it feeds through.
std::size_t loops_around(const std::string& block) {
  return compile_text(diagram(R"(<block type="Constant" name="r" value="1"/>
    <block type="Sum" name="e" signs="+-"/>)" +
                              block + R"(
    <connect from="r" to="e.1"/><connect from="e" to="b"/><connect from="b" to="e.2"/>)"))
      .algebraic_loops.size();
}

// The input the runs below sample, 3 sin(0.7 t) + 0.4, logged as "s": the recurrences read
// it from the log, to the bit.
const char* kInput = R"(<block type="Sine" name="s" amplitude="3" frequency="0.35/pi"
    bias="0.4"/><log signal="s"/>)";
const char* kTenSeconds = R"(<simulation stop="10" step="0.1"/>)";

}  // namespace

// --- DiscreteIntegrator ------------------------------------------------------------------

TEST_CASE("DiscreteIntegrator: ports, feedthrough by method, outputs and updates",
          "[blocks][discrete]") {
  const CompiledModel m = compile_text(diagram(R"(<block type="Constant" name="u" value="1, 2"/>
    <block type="DiscreteIntegrator" name="x" sample_time="0.1" initial="0.5, -0.5"/>
    <connect from="u" to="x"/>)"));
  const CompiledBlock& x = block_named(m, "x");
  CHECK(x.inputs[0].width == 2);
  CHECK(x.outputs[0].width == 2);
  CHECK(x.discrete_size == 2);
  CHECK(loops_around(R"(<block type="DiscreteIntegrator" name="b" sample_time="0.1"/>)") == 0);
  for (const char* method : {"backward", "trapezoidal"}) {
    CHECK(loops_around(std::string(R"(<block type="DiscreteIntegrator" name="b" method=")") +
                       method + R"(" sample_time="0.1"/>)") == 1);
  }

  // K T = 2 * 0.1; x = 1, u = 3.
  blocks::DiscreteIntegrator trapezoidal(
      SampleTime::discrete(0.1), 2, blocks::IntegrationMethod::kTrapezoidal,
      Eigen::VectorXd::Constant(1, 1), blocks::Limits(Eigen::VectorXd(), Eigen::VectorXd()));
  BlockHarness h(trapezoidal, {1});
  h.initialize();
  CHECK(h.discrete_state == std::vector<double>{1});
  h.set_input(0, {3});
  h.output();
  CHECK(h.value(0) == Approx(1 + 0.1 * 3).epsilon(1e-15));
  h.update();
  CHECK(h.discrete_state[0] == Approx(1 + 0.2 * 3).epsilon(1e-15));

  // Limited at 1.2: y and the state stop there.
  blocks::DiscreteIntegrator limited(
      SampleTime::discrete(0.1), 2, blocks::IntegrationMethod::kBackward,
      Eigen::VectorXd::Constant(1, 1),
      blocks::Limits(Eigen::VectorXd(), Eigen::VectorXd::Constant(1, 1.2)));
  BlockHarness l(limited, {1});
  l.initialize();
  l.set_input(0, {3});
  l.output();
  CHECK(l.value(0) == 1.2);
  l.update();
  CHECK(l.discrete_state[0] == 1.2);
}

TEST_CASE("DiscreteIntegrator: parameter and width errors", "[blocks][discrete][errors]") {
  CHECK(error_of(R"(<block type="DiscreteIntegrator" name="x" sample_time="0.1" method="rk4"/>)") ==
        "test.xml:3: error: block 'x' (DiscreteIntegrator): method must be 'forward', "
        "'backward' or 'trapezoidal', not 'rk4'");
  CHECK(
      error_of(
          R"(<block type="DiscreteIntegrator" name="x" sample_time="0.1" lower="2" upper="1"/>)") ==
      "test.xml:3: error: block 'x' (DiscreteIntegrator): lower is above upper");
  CHECK(
      error_of(
          R"(<block type="DiscreteIntegrator" name="x" sample_time="0.1" lower="0, 0" upper="1, 1, 1"/>)") ==
      "test.xml:3: error: block 'x' (DiscreteIntegrator): lower and upper have different "
      "lengths (2 and 3); use one length, or scalars");
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2, 3"/>
    <block type="DiscreteIntegrator" name="x" sample_time="0.1" upper="1, 2"/>
    <connect from="u" to="x"/>)") ==
        "test.xml:4: error: block 'x' (DiscreteIntegrator): input 'u' has width 3, but the "
        "limits have 2 elements");
  CHECK(error_of(R"(<block type="DiscreteIntegrator" name="x"/>)").find("sample_time") !=
        std::string::npos);
}

TEST_CASE("DiscreteIntegrator: the three methods, free and limited, against hand recurrences",
          "[blocks][discrete]") {
  const double K = 1.5, T = 0.1, x0 = -0.2;
  double worst = 0;
  for (const char* method : {"forward", "backward", "trapezoidal"}) {
    for (const bool limited : {false, true}) {
      INFO(method << (limited ? " limited" : ""));
      const double lo = limited ? -0.5 : -1e300, hi = limited ? 2 : 1e300;
      const Table t = run_text(diagram(std::string(kInput) + R"(
    <block type="DiscreteIntegrator" name="x" gain="1.5" initial="-0.2" sample_time="0.1"
           method=")" + method + (limited ? R"(" lower="-0.5" upper="2")" : R"(")") +
                                           R"(/>
    <connect from="s" to="x"/><log signal="x"/>)",
                                       kTenSeconds));
      const std::vector<double> y = t.column("x"), input = t.column("s");
      REQUIRE(y.size() == 101);
      const std::string m = method;
      std::vector<double> exact;
      double x = x0;
      for (std::size_t k = 0; k < y.size(); ++k) {
        const double u = input[k];
        const auto sat = [&](double v) { return std::min(std::max(v, lo), hi); };
        if (m == "forward") {
          exact.push_back(sat(x));
          x = sat(x + K * T * u);
        } else if (m == "backward") {
          x = sat(x + K * T * u);
          exact.push_back(x);
        } else {
          const double out = sat(x + K * T / 2 * u);
          exact.push_back(out);
          x = sat(out + K * T / 2 * u);
        }
      }
      const double error = max_difference(y, exact);
      worst = std::max(worst, error);
      CHECK(error <= 1e-15);
      if (limited) {  // both limits reached, so the limited recurrences are tested
        CHECK(*std::max_element(y.begin(), y.end()) == 2);
        CHECK(*std::min_element(y.begin(), y.end()) == -0.5);
      } else {
        CHECK(*std::max_element(y.begin(), y.end()) > 2.5);
      }
    }
  }
  INFO("worst " << worst);
  CHECK(worst <= 1e-15);
}

// --- DiscreteDerivative ------------------------------------------------------------------

TEST_CASE("DiscreteDerivative: ports, feedthrough, errors and the difference quotient",
          "[blocks][discrete]") {
  CHECK(loops_around(R"(<block type="DiscreteDerivative" name="b" sample_time="0.1"/>)") == 1);
  const CompiledModel m = compile_text(diagram(R"(<block type="Constant" name="u" value="1, 2"/>
    <block type="DiscreteDerivative" name="d" sample_time="0.1"/><connect from="u" to="d"/>)"));
  CHECK(block_named(m, "d").outputs[0].width == 2);
  CHECK(block_named(m, "d").discrete_size == 2);
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2, 3"/>
    <block type="DiscreteDerivative" name="d" sample_time="0.1" initial="1, 2"/>
    <connect from="u" to="d"/>)") ==
        "test.xml:4: error: block 'd' (DiscreteDerivative): input 'u' has width 3, but output "
        "'y' has width 2");

  const Table t = run_text(diagram(std::string(kInput) + R"(
    <block type="DiscreteDerivative" name="d" gain="2" initial="0.4" sample_time="0.1"/>
    <connect from="s" to="d"/><log signal="d"/>)",
                                   kTenSeconds));
  const std::vector<double> y = t.column("d"), input = t.column("s");
  REQUIRE(y.size() == 101);
  std::vector<double> exact;
  double previous = 0.4;
  for (std::size_t k = 0; k < y.size(); ++k) {
    exact.push_back(2 * (input[k] - previous) / 0.1);
    previous = input[k];
  }
  CHECK(y[0] == Approx(0).margin(1e-15));  // u(0) = u(-1) = 0.4
  const double error = max_difference(y, exact);
  INFO("error " << error);
  CHECK(error <= 1e-14);
}

// --- Memory ------------------------------------------------------------------------------

TEST_CASE("Memory: the previous hit's input at a discrete rate it inherits", "[blocks][discrete]") {
  // No direct feedthrough: a loop through it is no algebraic loop.
  CHECK(compile_text(diagram(R"(<block type="Sine" name="r"/>
    <block type="ZeroOrderHold" name="h" sample_time="0.1"/>
    <block type="Sum" name="e" signs="+-"/><block type="Memory" name="b"/>
    <connect from="r" to="h"/><connect from="h" to="e.1"/><connect from="e" to="b"/>
    <connect from="b" to="e.2"/>)"))
            .algebraic_loops.empty());
  const std::string body = std::string(kInput) + R"(
    <block type="ZeroOrderHold" name="h" sample_time="0.2"/>
    <block type="Memory" name="m" initial="-7"/>
    <connect from="s" to="h"/><connect from="h" to="m"/><log signal="m"/>)";
  const CompiledModel model = compile_text(diagram(body, kTenSeconds));
  CHECK(block_named(model, "m").sample_time == SampleTime::discrete(0.2));
  const Table t = run(model);
  const std::vector<double> y = t.column("m"), input = t.column("s");
  REQUIRE(y.size() == 101);
  // Logged every 0.1 s, held between the 0.2 s hits: at t = 0.2 j and 0.2 j + 0.1 the input
  // of hit j - 1.
  std::vector<double> exact;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const std::size_t hit = k / 2;
    exact.push_back(hit == 0 ? -7 : input[2 * (hit - 1)]);
  }
  const double error = max_difference(y, exact);
  INFO("error " << error);
  CHECK(error == 0);
}

TEST_CASE("Memory: the previous major step's input at the continuous rate", "[blocks][discrete]") {
  // Under fixed steps of 0.01 its output at each step is the input of the step before.
  const Table t = run_text(diagram(std::string(kInput) + R"(
    <block type="Memory" name="m" initial="-7"/><connect from="s" to="m"/><log signal="m"/>)",
                                   R"(<simulation stop="1" step="0.01" solver="rk4"/>)"));
  const std::vector<double> y = t.column("m"), input = t.column("s");
  REQUIRE(y.size() == 101);
  std::vector<double> exact{-7};
  exact.insert(exact.end(), input.begin(), input.end() - 1);
  CHECK(max_difference(y, exact) == 0);

  // Under an error-controlled solver too: its steps, not a grid (a state makes them).
  const Table adaptive = run_text(diagram(R"(<block type="Integrator" name="x" initial="1"/>
    <block type="Gain" name="k" gain="-1"/><block type="Memory" name="m"/>
    <connect from="x" to="k"/><connect from="k" to="x"/><connect from="x" to="m"/>
    <log signal="x"/><log signal="m"/>)",
                                          R"(<simulation stop="2" solver="dopri5"/>)"));
  const std::vector<double> x = adaptive.column("x"), m = adaptive.column("m");
  REQUIRE(x.size() > 5);
  CHECK(m[0] == 0);
  for (std::size_t k = 1; k < x.size(); ++k) CHECK(m[k] == x[k - 1]);

  // A loop through it is no algebraic loop, and a constant input makes it continuous: its
  // first output is the initial one, the constant after.
  CHECK(loops_around(R"(<block type="Memory" name="b"/>)") == 0);
  const CompiledModel constant = compile_text(diagram(R"(<block type="Constant" name="c" value="2"/>
    <block type="Memory" name="m" initial="5"/><block type="Gain" name="g" gain="3"/>
    <connect from="c" to="m"/><connect from="m" to="g"/><log signal="g"/>)",
                                                      R"(<simulation stop="0.03" step="0.01"/>)"));
  CHECK(block_named(constant, "m").sample_time == SampleTime::continuous());
  CHECK(block_named(constant, "g").sample_time == SampleTime::continuous());
  CHECK(run(constant).column("g") == std::vector<double>{15, 6, 6, 6});
}

// --- TappedDelay -------------------------------------------------------------------------

TEST_CASE("TappedDelay: ports, errors and the last n samples oldest first", "[blocks][discrete]") {
  CHECK(loops_around(R"(<block type="TappedDelay" name="b" delays="1" sample_time="0.1"/>)") == 0);
  const CompiledModel m = compile_text(diagram(R"(<block type="Constant" name="u" value="1"/>
    <block type="TappedDelay" name="d" delays="3" sample_time="0.1"/><connect from="u" to="d"/>)"));
  CHECK(block_named(m, "d").inputs[0].width == 1);
  CHECK(block_named(m, "d").outputs[0].width == 3);
  CHECK(error_of(R"(<block type="TappedDelay" name="d" delays="2.5" sample_time="0.1"/>)") ==
        "test.xml:3: error: block 'd' (TappedDelay): delays must be a whole number from 1 to 1e6");
  CHECK(
      error_of(
          R"(<block type="TappedDelay" name="d" delays="3" initial="1, 2" sample_time="0.1"/>)") ==
      "test.xml:3: error: block 'd' (TappedDelay): initial has 2 elements; give one value, or "
      "one per delay (3, oldest first)");
  CHECK(error_of(R"(<block type="Constant" name="u" value="1, 2"/>
    <block type="TappedDelay" name="d" sample_time="0.1"/><connect from="u" to="d"/>)")
            .find("takes width 1") != std::string::npos);

  const Table t = run_text(diagram(std::string(kInput) + R"(
    <block type="TappedDelay" name="d" delays="3" initial="10, 20, 30" sample_time="0.1"/>
    <block type="Demux" name="taps" outputs="3"/>
    <connect from="s" to="d"/><connect from="d" to="taps"/>
    <log signal="taps.1" name="oldest"/><log signal="taps.3" name="newest"/>)",
                                   kTenSeconds));
  const std::vector<double> oldest = t.column("oldest"), newest = t.column("newest"),
                            input = t.column("s");
  REQUIRE(oldest.size() == 101);
  std::vector<double> oldest_exact, newest_exact;
  for (std::size_t k = 0; k < oldest.size(); ++k) {
    oldest_exact.push_back(k < 3 ? 10 * (k + 1.0) : input[k - 3]);  // u(k-3)
    newest_exact.push_back(k < 1 ? 30 : input[k - 1]);              // u(k-1)
  }
  CHECK(max_difference(oldest, oldest_exact) == 0);
  CHECK(max_difference(newest, newest_exact) == 0);
}
