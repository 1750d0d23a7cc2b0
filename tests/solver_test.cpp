// Fixed-step solvers: convergence order and agreement with analytic solutions.
#include <catch2/catch.hpp>

#include <cmath>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// x' = -x, x(0) = 1, to t = 1 with `solver` at step h: the error at t = 1.
double decay_error(const std::string& solver, double h) {
  CompileOptions options;
  options.solver = solver;
  options.step = std::to_string(h);
  const Table t = run_text(diagram(R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="Gain" name="minus" gain="-1"/>
    <connect from="x" to="minus"/>
    <connect from="minus" to="x"/>
    <log signal="x" name="x"/>)",
                                   R"(<simulation stop="1"/>)"),
                           options);
  REQUIRE(t.times().back() == 1.0);
  return std::abs(t.column("x").back() - std::exp(-1.0));
}

}  // namespace

TEST_CASE("rk4 is fourth order, heun second, euler first", "[solver]") {
  const double rk4 = decay_error("rk4", 0.1) / decay_error("rk4", 0.05);
  const double heun = decay_error("heun", 0.1) / decay_error("heun", 0.05);
  const double euler = decay_error("euler", 0.01) / decay_error("euler", 0.005);
  INFO("error ratios when the step halves: rk4 " << rk4 << ", heun " << heun << ", euler "
                                                 << euler);
  CHECK(rk4 == Approx(16).epsilon(0.05));
  CHECK(heun == Approx(4).epsilon(0.05));
  CHECK(euler == Approx(2).epsilon(0.05));
}

TEST_CASE("mass-spring-damper matches its analytic solution to 1e-8 with rk4 at 1 ms",
          "[solver][examples]") {
  const Table t = run(compile_file(source_path("diagrams/examples/mass_spring_damper.xml")));
  const double m = 1, c = 0.4, k = 4, x0 = 1;
  const double wn = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1 - zeta * zeta), sigma = zeta * wn;
  const std::vector<double> time = t.times(), x = t.column("x"), v = t.column("v");
  REQUIRE(time.size() == 10001);
  double worst = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double s = time[i];
    const double exact =
        std::exp(-sigma * s) * x0 * (std::cos(wd * s) + sigma / wd * std::sin(wd * s));
    worst = std::max(worst, std::abs(x[i] - exact));
  }
  INFO("max |x - exact| = " << worst);
  CHECK(worst < 1e-8);
}

TEST_CASE("solver steps land on sample hits that fall between grid points", "[solver][rates]") {
  // Grid 0.1 s; a hold at 0.25 s forces major steps at 0.25, 0.75, ...
  const Table t = run_text(diagram(R"(
    <block type="Clock" name="clock"/>
    <block type="ZeroOrderHold" name="hold" sample_time="0.25"/>
    <block type="Integrator" name="ramp"/>
    <block type="Constant" name="one"/>
    <connect from="clock" to="hold"/>
    <connect from="one" to="ramp"/>
    <log signal="ramp" name="ramp"/>)",
                                   R"(<simulation stop="1" step="0.1"/>)"));
  const std::vector<double> time = t.times(), ramp = t.column("ramp");
  REQUIRE(time.size() == 13);  // 11 grid points and 0.25, 0.75
  CHECK(time[3] == 0.25);
  for (std::size_t i = 0; i < time.size(); ++i) CHECK(ramp[i] == Approx(time[i]).margin(1e-14));
}
