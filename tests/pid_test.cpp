// The PID controllers (blocks/pid.h), as tests/linear_blocks_test.cpp tests its family: ports
// and widths, feedthrough, outputs and derivatives for given inputs and state, parameter
// errors, and runs against exact answers: the continuous PID against closed forms (open loop
// and around a first-order plant with saturation and clamping), the DiscretePID against a
// hand recurrence with saturation and both anti-windups.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "pid.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::string error_of(const std::string& body) {
  return compile_error(diagram(body));
}

using blocks::AntiWindup;
using blocks::PIDForm;

blocks::PIDGains gains(double P, double I, double D, double N, PIDForm form = PIDForm::kParallel,
                       AntiWindup antiwindup = AntiWindup::kNone, double Kb = 1) {
  blocks::PIDGains g;
  g.P = P;
  g.I = I;
  g.D = D;
  g.N = N;
  g.form = form;
  g.antiwindup = antiwindup;
  g.Kb = Kb;
  return g;
}

Eigen::VectorXd limit(double v) {
  return Eigen::VectorXd::Constant(1, v);
}

blocks::PIDLaw law(const blocks::PIDGains& g, Eigen::VectorXd lower = {},
                   Eigen::VectorXd upper = {}, double initial = 0) {
  return blocks::PIDLaw(g, blocks::Limits(std::move(lower), std::move(upper)), limit(initial));
}

const char* kTight =
    R"(<simulation stop="4" step="0.05" solver="dopri5" rtol="1e-11" atol="1e-13"/>)";

}  // namespace

// --- PID ---------------------------------------------------------------------------------

TEST_CASE("PID: ports, widths and feedthrough", "[blocks][pid]") {
  const CompiledModel m = compile_text(diagram(R"(<block type="Constant" name="r" value="1, 2"/>
    <block type="PID" name="c" P="2" I="1" D="0.1"/>
    <block type="PID" name="i" P="0" I="3"/>
    <connect from="r" to="c"/><connect from="r" to="i"/>)"));
  const CompiledBlock& c = block_named(m, "c");
  REQUIRE(c.block->inputs().size() == 1);
  REQUIRE(c.block->outputs().size() == 1);
  CHECK(c.inputs[0].width == 2);
  CHECK(c.outputs[0].width == 2);
  CHECK(c.continuous_size == 4);                    // integrator and filter, per element
  CHECK(block_named(m, "i").continuous_size == 2);  // D = 0: no filter
  CHECK(c.block->inputs()[0].feedthrough == Feedthrough::kDirect);
  // A pure integral controller reads only its state: it may close a loop alone.
  CHECK(block_named(m, "i").block->inputs()[0].feedthrough == Feedthrough::kNone);
}

TEST_CASE("PID: outputs, derivatives and the anti-windups for a given state", "[blocks][pid]") {
  SECTION("parallel, unlimited") {
    blocks::PID b(law(gains(2, 3, 0.5, 10)));
    BlockHarness h(b, {1});
    h.initialize();
    CHECK(h.continuous_state == std::vector<double>{0, 0});
    h.continuous_state = {0.7, 0.2};  // integrator, filter
    h.set_input(0, {1.5});
    h.output();
    h.derivatives();
    const double d = 10 * (1.5 - 0.2);
    CHECK(h.value(0) == 2 * 1.5 + 0.7 + 0.5 * d);
    CHECK(h.derivative == std::vector<double>{3 * 1.5, d});
  }
  SECTION("ideal") {
    blocks::PID b(law(gains(2, 3, 0.5, 10, PIDForm::kIdeal), {}, {}, 0.25));
    BlockHarness h(b, {1});
    h.initialize();
    CHECK(h.continuous_state == std::vector<double>{0.25, 0});
    h.continuous_state = {0.7, 0.2};
    h.set_input(0, {1.5});
    h.output();
    h.derivatives();
    // P before the branches (Simulink's): the integrator's output 0.7 is u's, and it
    // integrates P I e.
    CHECK(h.value(0) == 2 * (1.5 + 0.5 * 10 * (1.5 - 0.2)) + 0.7);
    CHECK(h.derivative[0] == 2 * 3 * 1.5);
  }
  SECTION("clamping stops the integrator only while it pushes further out") {
    blocks::PID b(
        law(gains(2, 3, 0, 100, PIDForm::kParallel, AntiWindup::kClamping), {}, limit(1)));
    BlockHarness h(b, {1});
    h.initialize();
    h.set_input(0, {1});  // u = 2 > 1, and I e > 0
    h.output();
    h.derivatives();
    CHECK(h.value(0) == 1);
    CHECK(h.derivative[0] == 0);
    CHECK(h.modes == std::vector<double>{1, 1});
    h.continuous_state = {3};  // u = 3 - 0.2 > 1, but I e < 0 pulls it back in
    h.set_input(0, {-0.1});
    h.output();
    h.derivatives();
    CHECK(h.value(0) == 1);
    CHECK(h.derivative[0] == Approx(-0.3).epsilon(1e-15));
    CHECK(h.modes == std::vector<double>{1, 0});
  }
  SECTION("back-calculation feeds Kb (y - u) to the integrator") {
    blocks::PID b(
        law(gains(2, 3, 0, 100, PIDForm::kParallel, AntiWindup::kBackCalculation, 0.5), limit(-1)));
    BlockHarness h(b, {1});
    h.initialize();
    h.set_input(0, {-2});  // u = -4, y = -1
    h.output();
    h.derivatives();
    CHECK(h.value(0) == -1);
    CHECK(h.derivative[0] == 3 * -2 + 0.5 * (-1 - -4));
  }
}

TEST_CASE("PID: parameter and width errors", "[blocks][pid][errors]") {
  CHECK(error_of(R"(<block type="PID" name="c" N="0"/>)") ==
        "test.xml:3: error: block 'c' (PID): N must be positive: the derivative filter is "
        "N/(s+N)");
  CHECK(error_of(R"(<block type="PID" name="c" form="series"/>)") ==
        "test.xml:3: error: block 'c' (PID): form must be 'parallel' or 'ideal', not 'series'");
  CHECK(error_of(R"(<block type="PID" name="c" antiwindup="clamp" upper="1"/>)") ==
        "test.xml:3: error: block 'c' (PID): antiwindup must be 'none', 'clamping' or "
        "'backcalculation', not 'clamp'; did you mean 'clamping'?");
  CHECK(error_of(R"(<block type="PID" name="c" antiwindup="clamping"/>)") ==
        "test.xml:3: error: block 'c' (PID): antiwindup=\"clamping\" needs an output limit: "
        "give lower or upper");
  CHECK(error_of(R"(<block type="PID" name="c" lower="1" upper="-1"/>)") ==
        "test.xml:3: error: block 'c' (PID): lower is above upper");
  CHECK(error_of(R"(<block type="Constant" name="r" value="1, 2, 3"/>
    <block type="PID" name="c" upper="1, 2"/><connect from="r" to="c"/>)") ==
        "test.xml:4: error: block 'c' (PID): input 'e' has width 3, but the limits have 2 "
        "elements");
  CHECK(error_of(R"(<block type="DiscretePID" name="c" sample_time="0.1" method="euler"/>)") ==
        "test.xml:3: error: block 'c' (DiscretePID): method must be 'forward', 'backward' or "
        "'trapezoidal', not 'euler'");
}

TEST_CASE("PID: P + I + filtered D of a step and of sin t against their closed forms",
          "[blocks][pid]") {
  const double P = 2, I = 3, D = 0.5, N = 10, x0 = 0.25;
  const Table t = run_text(diagram(R"(<block type="Constant" name="one" value="1"/>
    <block type="Sine" name="s" frequency="0.5/pi"/>
    <block type="PID" name="step" P="2" I="3" D="0.5" N="10" initial="0.25"/>
    <block type="PID" name="wave" P="2" I="3" D="0.5" N="10"/>
    <connect from="one" to="step"/><connect from="s" to="wave"/>
    <log signal="step"/><log signal="wave"/>)",
                                   kTight));
  std::vector<double> step_exact, wave_exact;
  for (double time : t.times()) {
    // The filter's state f' = N (e - f) from 0: for e = 1, the derivative term D N e^{-Nt}.
    step_exact.push_back(P + x0 + I * time + D * N * std::exp(-N * time));
    const double f =
        (N * N * std::sin(time) - N * std::cos(time) + N * std::exp(-N * time)) / (1 + N * N);
    wave_exact.push_back(P * std::sin(time) + I * (1 - std::cos(time)) +
                         D * N * (std::sin(time) - f));
  }
  REQUIRE(t.times().back() == 4);
  CHECK(t.column("step").front() == P + x0 + D * N);  // the derivative's kick at t = 0
  const double step_error = max_difference(t.column("step"), step_exact);
  const double wave_error = max_difference(t.column("wave"), wave_exact);
  INFO("step " << step_error << ", wave " << wave_error);
  CHECK(step_error < 1e-9);
  CHECK(wave_error < 1e-9);
}

TEST_CASE("PID: a saturated PI loop around 1/(s+1) with clamping against its closed form",
          "[blocks][pid]") {
  // r = 1, e = r - y, u = 2e + ∫e limited to 1.5, y' = -y + u. From y = 0, u = 2 > 1.5: the
  // output is limited and the integrator clamped (I e > 0) until 2(1 - y) = 1.5, i.e.
  // y = 1.5(1 - e^{-t}) = 0.25 at t1 = ln 1.2. After: y' = -3y + 2 + x, x' = 1 - y from
  // (0.25, 0), y never reaching 1 (real poles), so nothing switches again.
  const auto loop = [](const std::string& antiwindup) {
    return run_text(diagram(R"(<block type="Constant" name="r" value="1"/>
    <block type="Sum" name="e" signs="+-"/>
    <block type="PID" name="c" P="2" I="1" upper="1.5" antiwindup=")" +
                                antiwindup + R"("/>
    <block type="TransferFunction" name="plant" numerator="1" denominator="1, 1"/>
    <connect from="r" to="e.1"/><connect from="plant" to="e.2"/>
    <connect from="e" to="c"/><connect from="c" to="plant"/>
    <log signal="plant" name="y"/><log signal="c" name="u"/>)",
                            R"(<simulation stop="5" step="0.05" solver="dopri5" rtol="1e-11"
                                atol="1e-13"/>)"));
  };
  const double t1 = std::log(1.2);
  Eigen::Matrix3d M;
  M << -3, 1, 2, -1, 0, 1, 0, 0, 0;  // d/dt (y, x, 1)
  const auto exact = [&](double time) {
    if (time <= t1) return 1.5 * (1 - std::exp(-time));
    const Eigen::Matrix3d flow = (M * (time - t1)).exp();
    return (flow * Eigen::Vector3d(0.25, 0, 1))[0];
  };
  const Table t = loop("clamping");
  std::vector<double> y_exact;
  for (double time : t.times()) y_exact.push_back(exact(time));
  const double error = max_difference(t.column("y"), y_exact);
  INFO("error " << error);
  CHECK(error < 1e-9);
  CHECK(t.column("u").front() == 1.5);
  // The one switch, out of the limit at t1, located once.
  CHECK(t.summary.zero_crossings == 1);
  // Without anti-windup the integrator winds up over [0, t1] and the answer is another.
  const Table wound = loop("none");
  std::vector<double> wound_exact;
  for (double time : wound.times()) wound_exact.push_back(exact(time));
  CHECK(max_difference(wound.column("y"), wound_exact) > 1e-2);
}

// --- DiscretePID -------------------------------------------------------------------------

TEST_CASE("DiscretePID: ports, feedthrough and an output for a given state",
          "[blocks][pid][discrete]") {
  const CompiledModel m = compile_text(diagram(R"(<block type="Constant" name="r" value="1, 2"/>
    <block type="DiscretePID" name="c" P="2" I="1" D="0.1" sample_time="0.1"/>
    <block type="DiscretePID" name="f" P="0" I="1" sample_time="0.1"/>
    <block type="DiscretePID" name="b" P="0" I="1" sample_time="0.1" method="backward"/>
    <connect from="r" to="c"/><connect from="r" to="f"/><connect from="r" to="b"/>)"));
  const CompiledBlock& c = block_named(m, "c");
  CHECK(c.inputs[0].width == 2);
  CHECK(c.outputs[0].width == 2);
  CHECK(c.discrete_size == 4);
  CHECK(c.block->inputs()[0].feedthrough == Feedthrough::kDirect);
  // Forward Euler's integrator is a delay; backward Euler's reads e(k).
  CHECK(block_named(m, "f").block->inputs()[0].feedthrough == Feedthrough::kNone);
  CHECK(block_named(m, "b").block->inputs()[0].feedthrough == Feedthrough::kDirect);

  blocks::DiscretePID b(law(gains(2, 3, 0.5, 10)), SampleTime::discrete(0.1),
                        blocks::IntegrationMethod::kTrapezoidal);
  BlockHarness h(b, {1});
  h.initialize();
  h.discrete_state = {0.7, 0.2};
  h.set_input(0, {1.5});
  h.output();
  const double d = 10 * (1.5 - 0.2) / (1 + 0.5 * 10 * 0.1);
  CHECK(h.value(0) == Approx(2 * 1.5 + 0.7 + 0.05 * 3 * 1.5 + 0.5 * d).epsilon(1e-15));
  h.update();
  CHECK(h.discrete_state[0] == Approx(0.7 + 0.1 * 3 * 1.5).epsilon(1e-15));
  CHECK(h.discrete_state[1] == Approx(0.2 + 0.1 * d).epsilon(1e-15));
}

TEST_CASE("DiscretePID: saturation and both anti-windups against a hand recurrence",
          "[blocks][pid][discrete]") {
  // e(k) = 2 sin(k T) + 0.2 (read from the log, to the bit) drives the output into both limits,
  // long enough to wind up.
  const double T = 0.1, P = 2, I = 0.5, D = 0.3, N = 5, Kb = 1.5, lo = -1, hi = 1.2, x0 = 0.1;
  struct Case {
    std::string method, antiwindup, form;
  };
  const auto recurrence = [&](const Case& c, const std::vector<double>& error) {
    const double s = c.method == "forward" ? 0 : c.method == "backward" ? 1 : 0.5;
    double xi = x0, xf = 0;
    std::vector<double> y;
    for (const double e : error) {
      const double d = N * (e - xf) / (1 + s * N * T);
      // The ideal form: P before the branches, its integrator integrating P I e.
      double w = (c.form == "ideal" ? P : 1) * I * e;
      const double integral = xi + s * T * w;
      const double u = c.form == "ideal" ? P * (e + D * d) + integral : P * e + integral + D * d;
      const double sat = std::min(std::max(u, lo), hi);
      y.push_back(sat);
      if (c.antiwindup == "clamping" && ((u > hi && w > 0) || (u < lo && w < 0))) w = 0;
      if (c.antiwindup == "backcalculation") w += Kb * (sat - u);
      xi += T * w;
      xf += T * d;
    }
    return y;
  };
  std::vector<std::vector<double>> outputs;
  double worst = 0;
  for (const char* method : {"forward", "backward", "trapezoidal"}) {
    for (const char* antiwindup : {"none", "clamping", "backcalculation"}) {
      for (const char* form : {"parallel", "ideal"}) {
        const Case c{method, antiwindup, form};
        INFO(method << " " << antiwindup << " " << form);
        const Table t = run_text(
            diagram(R"(<block type="Sine" name="s" amplitude="2" frequency="0.5/pi" bias="0.2"/>
    <block type="DiscretePID" name="c" P="2" I="0.5" D="0.3" N="5" Kb="1.5" lower="-1"
           upper="1.2" initial="0.1" sample_time="0.1" method=")" +
                        c.method + R"(" antiwindup=")" + c.antiwindup + R"(" form=")" + c.form +
                        R"("/>
    <connect from="s" to="c"/><log signal="s"/><log signal="c"/>)",
                    R"(<simulation stop="12" step="0.1"/>)"));
        const std::vector<double> y = t.column("c");
        REQUIRE(y.size() == 121);
        const double error = max_difference(y, recurrence(c, t.column("s")));
        worst = std::max(worst, error);
        CHECK(error < 1e-13);
        CHECK(*std::max_element(y.begin(), y.end()) == hi);
        // (the ideal form's doubled integral winds up past the lower limit unless held)
        if (c.form == "parallel" || c.antiwindup != "none") {
          CHECK(*std::min_element(y.begin(), y.end()) == lo);
        }
        outputs.push_back(y);
      }
    }
  }
  INFO("worst " << worst);
  CHECK(worst < 1e-13);
  // Each anti-windup changes the answer: the checks above compare different sequences.
  CHECK(max_difference(outputs[0], outputs[2]) > 0.1);  // forward parallel: none, clamping
  CHECK(max_difference(outputs[0], outputs[4]) > 0.1);  // none, backcalculation
  CHECK(max_difference(outputs[2], outputs[4]) > 0.01);
}

TEST_CASE("an I-only PID reads e directly when clamping chooses its mode from it",
          "[blocks][pid]") {
  // Clamping decides at a major step from this instant's e: so e must be computed first.
  const auto clamping = make_builtin_block(
      "PID", {{"P", "0"}, {"I", "2"}, {"upper", "1"}, {"antiwindup", "clamping"}});
  CHECK(clamping->inputs().at(0).feedthrough == Feedthrough::kDirect);
  const auto free = make_builtin_block("PID", {{"P", "0"}, {"I", "2"}, {"upper", "1"}});
  CHECK(free->inputs().at(0).feedthrough == Feedthrough::kNone);
}

TEST_CASE("PID in the ideal form: P applied before its branches, against closed forms",
          "[blocks][pid]") {
  // e = 1.5 from t = 0 into P (1 + I/s + D N s/(s + N)), the integrator starting at x0 (u's
  // units): u(t) = P e + x0 + P I e t + P D N e exp(-N t), the filter starting at 0.
  const double P = 2, I = 3, D = 0.5, N = 10, e = 1.5, x0 = 0.25;
  const Table t =
      run_text(diagram(R"(<block type="Constant" name="e" value="1.5"/>
    <block type="PID" name="c" P="2" I="3" D="0.5" N="10" form="ideal" initial="0.25"/>
    <connect from="e" to="c"/><log signal="c" name="u"/>)",
                       R"(<simulation stop="1" solver="dopri5" rtol="1e-11" atol="1e-12"/>)"));
  const std::vector<double> time = t.times(), u = t.column("u");
  double error = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double exact = P * e + x0 + P * I * e * time[k] + P * D * N * e * std::exp(-N * time[k]);
    error = std::max(error, std::abs(u[k] - exact));
  }
  INFO("error " << error);
  CHECK(error < 1e-9);

  // Limited at upper = 1 with back-calculation (D = 0), e = 1.5 until t = 1: u = P e + x
  // stays above the limit while x' = P I e + Kb (1 - P e - x), so x(t) = x_inf + (x0 - x_inf)
  // exp(-Kb t), x_inf = P I e / Kb + 1 - P e (Kb acts on x as in the parallel form, not
  // scaled by P). From t = 1, e = -1.5: u = -1.5 P + x(1) - 1.5 P I (t - 1), below the limit.
  const double Kb = 2, x_inf = P * I * e / Kb + 1 - P * e;
  const double x1 = x_inf + (x0 - x_inf) * std::exp(-Kb);
  const Table limited =
      run_text(diagram(R"(<block type="Step" name="e" before="1.5" after="-1.5"/>
    <block type="PID" name="c" P="2" I="3" form="ideal" initial="0.25" upper="1"
           antiwindup="backcalculation" Kb="2"/>
    <connect from="e" to="c"/><log signal="c" name="y"/>)",
                       R"(<simulation stop="1.5" solver="dopri5" rtol="1e-11" atol="1e-12"/>)"));
  const std::vector<double> when = limited.times(), y = limited.column("y");
  double after = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (when[k] < 1) {
      CHECK(y[k] == 1);
    } else {
      after = std::max(after, std::abs(y[k] - (-P * e + x1 - P * I * e * (when[k] - 1))));
    }
  }
  INFO("error after the step " << after);
  CHECK(after < 1e-9);
}
