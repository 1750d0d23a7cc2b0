// Metrics: each reduction against values worked out by hand, in a diagram and alone.
#include <catch2/catch.hpp>

#include <cmath>

#include "blockflow/diagram.h"
#include "blockflow/metrics.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

double reduce(Reduction r, const std::vector<std::pair<double, double>>& samples, bool held,
              double from = -1e300, double to = 1e300) {
  MetricSpec spec;
  spec.reduction = r;
  spec.from = from;
  spec.to = to;
  spec.held = held;
  MetricAccumulator m(spec);
  for (const auto& [t, v] : samples) m.add(t, v);
  return m.value();
}

}  // namespace

TEST_CASE("reductions of a continuous ramp e(t) = t sampled every 0.5 s", "[metrics]") {
  const std::vector<std::pair<double, double>> ramp{{0, 0}, {0.5, 0.5}, {1, 1}, {1.5, 1.5}, {2, 2}};
  CHECK(reduce(Reduction::kMax, ramp, false) == 2);
  CHECK(reduce(Reduction::kMin, ramp, false) == 0);
  CHECK(reduce(Reduction::kMaxAbs, ramp, false) == 2);
  CHECK(reduce(Reduction::kFinal, ramp, false) == 2);
  CHECK(reduce(Reduction::kMean, ramp, false) == 1);  // the trapezoid is exact on a line
  CHECK(reduce(Reduction::kIae, ramp, false) == 2);
  // The trapezoid on t^2 with h = 0.5: 0.5 (0/2 + 0.25 + 1 + 2.25 + 4/2) = 2.75.
  CHECK(reduce(Reduction::kIse, ramp, false) == 2.75);
  CHECK(reduce(Reduction::kRms, ramp, false) == std::sqrt(2.75 / 2));
  CHECK(reduce(Reduction::kItae, ramp, false) == 2.75);  // t |t| = t^2 here
  // A window keeps the samples at 1 <= t <= 1.5.
  CHECK(reduce(Reduction::kMean, ramp, false, 1, 1.5) == 1.25);
  CHECK(reduce(Reduction::kMax, ramp, false, 1, 1.5) == 1.5);
  CHECK(std::isnan(reduce(Reduction::kMax, ramp, false, 3, 4)));   // nothing inside
  CHECK(std::isnan(reduce(Reduction::kMean, ramp, false, 1, 1)));  // an instant: no average
}

TEST_CASE("reductions of a held staircase: 1 from 0, -2 from 1, then 5 at 2", "[metrics]") {
  const std::vector<std::pair<double, double>> steps{{0, 1}, {0.5, 1}, {1, -2}, {2, 5}};
  CHECK(reduce(Reduction::kIae, steps, true) == 3);
  CHECK(reduce(Reduction::kIse, steps, true) == 5);
  CHECK(reduce(Reduction::kMean, steps, true) == -0.5);
  CHECK(reduce(Reduction::kRms, steps, true) == std::sqrt(2.5));
  // t |v|: 1 (1 - 0)/2 + 2 (4 - 1)/2 = 3.5, exact on each step.
  CHECK(reduce(Reduction::kItae, steps, true) == 3.5);
  CHECK(reduce(Reduction::kMin, steps, true) == -2);
  CHECK(reduce(Reduction::kFinal, steps, true) == 5);
}

TEST_CASE("a diagram's metrics come out of the run", "[metrics]") {
  const Table t = run_text(diagram(R"(
    <block type="Clock" name="t"/>
    <block type="ZeroOrderHold" name="held" sample_time="1"/>
    <connect from="t" to="held"/>
    <metric name="iae" signal="t" reduce="iae"/>
    <metric name="itae_late" signal="t" reduce="itae" from="1"/>
    <metric name="held_mean" signal="held" reduce="mean"/>
    <metric name="last" signal="held" reduce="final"/>)",
                                   R"(<simulation stop="2" step="0.25"/>)"));
  const std::vector<MetricValue>& m = t.summary.metrics;
  REQUIRE(m.size() == 4);
  CHECK(m[0].name == "iae");
  CHECK(m[0].value == Approx(2).epsilon(1e-15));
  // t^2 on [1, 2]: 7/3. Without states the clock is known inside each step, and Boole's
  // rule on its quarters is exact for it (the trapezoid on the steps gave 2.34375).
  CHECK(m[1].value == Approx(7.0 / 3).epsilon(1e-15));
  // The staircase 0 on [0, 1), 1 on [1, 2): mean 0.5.
  CHECK(m[2].value == Approx(0.5).epsilon(1e-15));
  CHECK(m[3].value == 2);
}

TEST_CASE("metric errors name the metric and its line", "[metrics][errors]") {
  const std::string blocks = R"(
    <block type="Clock" name="t"/>
    <block type="Mux" name="two" inputs="2"/>
    <connect from="t" to="two.1"/><connect from="t" to="two.2"/>)";
  CHECK(compile_error(diagram(blocks + R"(
    <metric name="m" signal="t" reduce="maxabs"/>)")) ==
        "test.xml:7: error: metric 'm': unknown reduce 'maxabs'; did you mean 'max_abs'? "
        "(reductions: max, min, max_abs, mean, rms, final, iae, ise, itae, rise_time, "
        "settling_time, overshoot, peak_time, steady_state_error)");
  CHECK(compile_error(diagram(blocks + R"(
    <metric name="m" signal="two" reduce="max"/>)")) ==
        "test.xml:7: error: metric 'm': signal 'two' is 2 wide; a metric reads a scalar signal");
  CHECK(compile_error(diagram(blocks + R"(
    <metric name="m" signal="t" reduce="max" from="0.5" to="0.2"/>)")) ==
        "test.xml:7: error: metric 'm': the window [0.5, 0.2] is empty (from > to)");
  // After the run's end (--stop shorter than the diagram's): no value, not an error.
  const Table late = run_text(diagram(blocks + R"(
    <metric name="m" signal="t" reduce="max" from="5"/>)"));
  CHECK(std::isnan(late.summary.metrics.at(0).value));
  CHECK(compile_error(diagram(blocks + R"(
    <metric name="m" signal="t" reduce="max"/><metric name="m" signal="t" reduce="min"/>)")) ==
        "test.xml:7: error: metric 'm' is defined twice");
  CHECK(compile_error(diagram(blocks + R"(
    <metric name="m" signal="nothing" reduce="max"/>)"))
            .find("test.xml:7: error:") == 0);
}

TEST_CASE("figures: panels with and without a y range, and their errors", "[figures][errors]") {
  const std::string clock = R"(<block type="Clock" name="t"/><log signal="t" name="t"/>)";
  const DiagramDefinition d = load_diagram_text(diagram(clock + R"(
    <figure name="f" file="f.png"><plot signals="t" yrange="-0.5 : 2e-1"/><plot signals="t"/>
    </figure>)"),
                                                "test.xml");
  REQUIRE(d.figures.size() == 1);
  REQUIRE(d.figures[0].plots.size() == 2);
  REQUIRE(d.figures[0].plots[0].yrange.has_value());
  CHECK(d.figures[0].plots[0].yrange->first == -0.5);
  CHECK(d.figures[0].plots[0].yrange->second == 0.2);
  CHECK_FALSE(d.figures[0].plots[1].yrange.has_value());
  for (const char* bad : {"1:0", "1", "a:b", "0:1:2", ":1", "0:inf"}) {
    INFO(bad);
    CHECK(compile_error(diagram(clock +
                                R"(<figure name="f" file="f.png"><plot signals="t" yrange=")" +
                                bad + R"("/></figure>)")) ==
          std::string("test.xml:3: error: attribute 'yrange' of <plot> must be LO:HI with LO < "
                      "HI, not '") +
              bad + "'");
  }
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// A sine of `hz` beside an integrator (so that the run has a state and dopri5 takes its own
// steps), with `metrics`, under dopri5 at rtol 1e-3 with steps of at most `max_step`.
Table sine_run(const std::string& metrics, double max_step, double stop = 1, double hz = 1,
               double amplitude = 1) {
  return run_text(diagram(R"(
    <block type="Sine" name="s" frequency=")" +
                              number_text(hz) + R"(" amplitude=")" + number_text(amplitude) + R"("/>
    <block type="Integrator" name="x"/>
    <connect from="s" to="x"/>)" +
                              metrics,
                          R"(<simulation stop=")" + number_text(stop) +
                              R"(" solver="dopri5" rtol="1e-3" max_step=")" +
                              number_text(max_step) + R"("/>)"));
}

}  // namespace

TEST_CASE("extremes are located inside the solver's steps, whatever the step", "[metrics]") {
  for (const double max_step : {1.0, 0.3, 0.17, 0.11, 0.05}) {
    INFO("max_step " << max_step);
    const Table t = sine_run(R"(<metric name="max" signal="s" reduce="max"/>
      <metric name="min" signal="s" reduce="min"/>
      <metric name="max_abs" signal="s" reduce="max_abs"/>)",
                             max_step);
    const std::vector<MetricValue>& m = t.summary.metrics;
    CHECK(std::abs(m[0].value - 1) < 1e-9);
    CHECK(std::abs(m[1].value + 1) < 1e-9);
    CHECK(std::abs(m[2].value - 1) < 1e-9);
  }
}

TEST_CASE("a projectile's apex, from the state, between dopri5's steps", "[metrics]") {
  // h' = v, v' = -g from v(0) = 10: dopri5 is exact on this and takes steps as long as it
  // may, so the apex v0^2 / (2 g) at t = v0 / g lies inside one.
  const Table t = run_text(diagram(R"(
    <block type="Constant" name="g" value="-9.81"/>
    <block type="Integrator" name="v" initial="10"/>
    <block type="Integrator" name="h"/>
    <connect from="g" to="v"/><connect from="v" to="h"/>
    <metric name="apex" signal="h" reduce="max"/>
    <metric name="peak_time" signal="h" reduce="peak_time" target="5"/>)",
                                   R"(<simulation stop="2" solver="dopri5" rtol="1e-6"/>)"));
  CHECK(t.summary.solver.accepted < 10);
  CHECK(t.summary.metrics[0].value == Approx(100 / (2 * 9.81)).epsilon(1e-12));
  CHECK(t.summary.metrics[1].value == Approx(10 / 9.81).epsilon(1e-7));
}

TEST_CASE("integrals use the dense output: Boole's rule on each step's quarters", "[metrics]") {
  // Against closed forms, on steps of 0.1 s; the trapezoid on the steps is off by 1e-2.
  const double w = 2 * kPi * 1.3;
  const Table t = sine_run(R"(<metric name="ise" signal="s" reduce="ise"/>
      <metric name="iae" signal="s" reduce="iae" from="0" to="1.3"/>
      <metric name="mean" signal="s" reduce="mean" from="0.13" to="0.77"/>
      <metric name="rms" signal="s" reduce="rms"/>
      <metric name="final" signal="s" reduce="final" to="0.77"/>
      <metric name="sse" signal="s" reduce="steady_state_error" target="1" to="0.77"/>)",
                           0.1, 1, 1.3, 2);
  const std::vector<MetricValue>& m = t.summary.metrics;
  const double ise = 4 * (0.5 - std::sin(2 * w) / (4 * w));
  CHECK(std::abs(m[0].value - ise) < 1e-5);
  CHECK(std::abs(m[3].value - std::sqrt(ise)) < 1e-5);
  // The window [0.13, 0.77] ends inside steps: it is integrated from and to there.
  const double mean = 2 * (std::cos(w * 0.13) - std::cos(w * 0.77)) / (w * 0.64);
  CHECK(std::abs(m[2].value - mean) < 1e-6);
  // The last value is the one at `to`, not at the last step before it.
  CHECK(m[4].value == Approx(2 * std::sin(w * 0.77)).epsilon(1e-14));
  CHECK(m[5].value == Approx(1 - 2 * std::sin(w * 0.77)).epsilon(1e-14));

  // |sin 2 pi t| turns at each half period: iae is integrated piece by piece.
  const Table u = sine_run(R"(<metric name="iae" signal="s" reduce="iae"/>
      <metric name="itae" signal="s" reduce="itae" to="1"/>)",
                           0.1, 1.3);
  const double iae = 2 / kPi + (1 - std::cos(0.6 * kPi)) / (2 * kPi);
  CHECK(std::abs(u.summary.metrics[0].value - iae) < 1e-7);
  CHECK(std::abs(u.summary.metrics[1].value - 1 / kPi) < 1e-7);
}

namespace {

// The unit step response of y'' + 2 zeta w y' + w^2 y = w^2 u, in closed form.
constexpr double kZeta = 0.3, kOmega = 2;
double second_order(double t) {
  const double root = std::sqrt(1 - kZeta * kZeta);
  const double wd = kOmega * root;
  return 1 - std::exp(-kZeta * kOmega * t) * (std::cos(wd * t) + kZeta / root * std::sin(wd * t));
}
// Where f(t) = level in [lo, hi], f(lo) and f(hi) on either side.
template <typename F>
double solve(F f, double level, double lo, double hi) {
  const bool rising = f(hi) > f(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = (lo + hi) / 2;
    ((f(mid) < level) == rising ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

std::string second_order_diagram(const std::string& simulation, const std::string& target) {
  const std::string t = target.empty() ? "" : " target=\"" + target + "\"";
  return diagram(R"(
    <block type="Step" name="u" time="0"/>
    <block type="Sum" name="e" signs="+-"/>
    <block type="Gain" name="k" gain=")" +
                     number_text(kOmega * kOmega) + R"("/>
    <block type="Sum" name="a" signs="+-"/>
    <block type="Integrator" name="v"/>
    <block type="Gain" name="d" gain=")" +
                     number_text(2 * kZeta * kOmega) + R"("/>
    <block type="Integrator" name="y"/>
    <connect from="u" to="e.1"/><connect from="y" to="e.2"/><connect from="e" to="k"/>
    <connect from="k" to="a.1"/><connect from="d" to="a.2"/><connect from="a" to="v"/>
    <connect from="v" to="d"/><connect from="v" to="y"/>
    <metric name="rise_time" signal="y" reduce="rise_time")" +
                     t + R"(/>
    <metric name="settling_time" signal="y" reduce="settling_time")" +
                     t + R"(/>
    <metric name="settling_5" signal="y" reduce="settling_time" band="0.05")" +
                     t + R"(/>
    <metric name="overshoot" signal="y" reduce="overshoot")" +
                     t + R"(/>
    <metric name="peak_time" signal="y" reduce="peak_time")" +
                     t + R"(/>)",
                 simulation);
}

}  // namespace

TEST_CASE("step-response reductions against a second-order system's closed form", "[metrics]") {
  const double root = std::sqrt(1 - kZeta * kZeta);
  const double peak_time = kPi / (kOmega * root);
  const double overshoot = 100 * std::exp(-kZeta * kPi / root);
  const double rise = solve(second_order, 0.9, 0, peak_time) - solve(second_order, 0.1, 0, 1);
  // The last time |y - 1| is the band: on the last stretch the response leaves it from.
  auto settling = [&](double band) {
    double last_out = 0;
    for (double t = 0; t < 30; t += 1e-3) {
      if (std::abs(second_order(t) - 1) > band) last_out = t;
    }
    const double side = second_order(last_out) > 1 ? 1 + band : 1 - band;
    return solve(second_order, side, last_out, last_out + 1e-3);
  };
  const double settling_2 = settling(0.02), settling_5 = settling(0.05);

  struct Case {
    const char* name;
    std::string simulation, target;
    double time_tolerance;  // of the peak time: a fixed step's grid
  };
  const Case cases[] = {
      {"dopri5", R"(<simulation stop="30" solver="dopri5" rtol="1e-10" atol="1e-12"/>)", "", 1e-6},
      {"dopri5, target 1", R"(<simulation stop="30" solver="dopri5" rtol="1e-10" atol="1e-12"/>)",
       "1", 1e-6},
      {"rk4", R"(<simulation stop="30" solver="rk4" step="1e-3"/>)", "1", 5e-4},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const Table t = run_text(second_order_diagram(c.simulation, c.target));
    const std::vector<MetricValue>& m = t.summary.metrics;
    CHECK(m[0].value == Approx(rise).epsilon(1e-6));
    CHECK(m[1].value == Approx(settling_2).epsilon(1e-6));
    CHECK(m[2].value == Approx(settling_5).epsilon(1e-6));
    CHECK(m[3].value == Approx(overshoot).epsilon(1e-6));
    CHECK(std::abs(m[4].value - peak_time) < c.time_tolerance);
  }
  // Against a target the response does not reach: never settled, no rise to 90 %.
  const Table far =
      run_text(second_order_diagram(R"(<simulation stop="30" solver="dopri5" rtol="1e-8"/>)", "2"));
  CHECK(std::isnan(far.summary.metrics[0].value));
  CHECK(std::isnan(far.summary.metrics[1].value));
}

TEST_CASE("steady_state_error and the step-response attributes' errors", "[metrics][errors]") {
  const std::string clock = R"(<block type="Clock" name="t"/>)";
  const Table t = run_text(diagram(clock + R"(
    <metric name="sse" signal="t" reduce="steady_state_error" target="1.5"/>)"));
  CHECK(t.summary.metrics[0].value == Approx(0.5).epsilon(1e-15));
  CHECK(compile_error(diagram(clock + R"(
    <metric name="m" signal="t" reduce="steady_state_error"/>)")) ==
        "test.xml:4: error: metric 'm': steady_state_error needs target=, the value the signal "
        "should settle at");
  CHECK(compile_error(diagram(clock + R"(
    <metric name="m" signal="t" reduce="max" target="1"/>)")) ==
        "test.xml:4: error: metric 'm': target applies to the step-response reductions "
        "(rise_time, settling_time, overshoot, peak_time, steady_state_error), not to max");
  CHECK(compile_error(diagram(clock + R"(
    <metric name="m" signal="t" reduce="rise_time" band="0.1"/>)")) ==
        "test.xml:4: error: metric 'm': band applies to settling_time only, not to rise_time");
  CHECK(compile_error(diagram(clock + R"(
    <metric name="m" signal="t" reduce="settling_time" band="2"/>)")) ==
        "test.xml:4: error: metric 'm': band must be between 0 and 1 (a fraction of the step; "
        "got 2)");
}

TEST_CASE("a held signal's step response jumps at its hits", "[metrics]") {
  MetricSpec spec;
  spec.held = true;
  auto value = [&](Reduction r) {
    spec.reduction = r;
    MetricAccumulator m(spec);
    for (const auto& [t, v] :
         std::vector<std::pair<double, double>>{{0, 0}, {1, 0.5}, {2, 1.2}, {3, 0.99}, {4, 1}}) {
      m.add(t, v);
    }
    return m.value();
  };
  CHECK(value(Reduction::kRiseTime) == 1);  // 10 % at the jump at 1, 90 % at the one at 2
  CHECK(value(Reduction::kSettlingTime) == 3);
  CHECK(value(Reduction::kOvershoot) == Approx(20));
  CHECK(value(Reduction::kPeakTime) == 2);
}

TEST_CASE("a metric reads a subsystem's outport, as a log does", "[metrics][hierarchy]") {
  const Table t = run_text(diagram(R"(
    <block type="Clock" name="t"/>
    <subsystem name="motor">
      <inport name="u"/><outport name="y"/>
      <block type="Gain" name="k" gain="3"/>
      <connect from="u" to="k"/><connect from="k" to="y"/>
    </subsystem>
    <connect from="t" to="motor.u"/>
    <log signal="motor.y"/>
    <metric name="peak" signal="motor.y" reduce="max"/>
    <metric name="inside" signal="motor.k" reduce="final"/>)"));
  CHECK(t.summary.metrics.at(0).value == Approx(3).epsilon(1e-15));
  CHECK(t.summary.metrics.at(1).value == Approx(3).epsilon(1e-15));
}
