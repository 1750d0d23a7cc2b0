// The continuous blocks of blocks/continuous.h beyond the Integrator (tested with the
// engine): Derivative, by the block tests' template: ports, feedthrough, outputs from one
// major step to the next, and runs against exact answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

TEST_CASE("Derivative: ports, feedthrough and the quotient from step to step",
          "[blocks][continuous]") {
  const auto d = make_builtin_block("Derivative");
  REQUIRE(d->inputs().size() == 1);
  CHECK(d->inputs()[0].name == "u");
  CHECK(d->inputs()[0].feedthrough == Feedthrough::kDirect);
  REQUIRE(d->outputs().size() == 1);
  CHECK(d->outputs()[0].depends_on.on_direct_inputs());
  CHECK(d->sample_time() == SampleTime::continuous());

  BlockHarness h(*d, {2});
  h.initialize();
  h.set_input(0, {1, -1});
  h.output(0);  // the first step: 0
  CHECK(h.value(0, 0) == 0);
  h.update(0);
  h.set_input(0, {2, 1});
  h.output(0.5);  // (u - u(0)) / 0.5
  CHECK(h.value(0, 0) == 2);
  CHECK(h.value(0, 1) == 4);
  h.update(0.5);
  h.set_input(0, {7, 7});
  h.output(0.5);  // at the last major step again: what it gave there
  CHECK(h.value(0, 0) == 2);
  h.output(0.75);  // inside the next step: the quotient since the last major step
  CHECK(h.value(0, 0) == 20);
}

TEST_CASE("Derivative: the difference quotients of a sine and a ramp", "[blocks][continuous]") {
  // Under fixed steps h: y(t_k) = (u(t_k) - u(t_k-1)) / h, to the bit, and that is
  // A w cos(w (t_k - h/2)) within A w^3 h^2 / 24.
  const Table t = run_text(diagram(R"(<block type="Sine" name="u" amplitude="3"
      frequency="0.5"/><block type="Derivative" name="d"/><connect from="u" to="d"/>
    <log signal="u" name="u"/><log signal="d" name="d"/>)",
                                   R"(<simulation stop="2" step="0.01"/>)"));
  const std::vector<double> time = t.times(), u = t.column("u"), d = t.column("d");
  REQUIRE(d.size() == 201);
  CHECK(d[0] == 0);
  const double w = 3.141592653589793, h = 0.01;
  double error = 0;
  for (std::size_t k = 1; k < d.size(); ++k) {
    CHECK(d[k] == (u[k] - u[k - 1]) / (time[k] - time[k - 1]));
    error = std::max(error, std::abs(d[k] - 3 * w * std::cos(w * (time[k] - h / 2))));
  }
  INFO("error " << error);
  CHECK(error <= 3 * w * w * w * h * h / 24 + 1e-12);

  // A ramp's, under an error-controlled solver (a state makes its steps): the slope at every
  // step but the first.
  const Table ramp = run_text(diagram(R"(<block type="Ramp" name="u" slope="3"/>
    <block type="Derivative" name="d"/><block type="Integrator" name="x"/>
    <connect from="u" to="d"/><connect from="d" to="x"/><log signal="d" name="d"/>)",
                                      R"(<simulation stop="2" solver="dopri5"/>)"));
  const std::vector<double> slope = ramp.column("d");
  REQUIRE(slope.size() > 3);
  for (std::size_t k = 1; k < slope.size(); ++k) CHECK(slope[k] == Approx(3).epsilon(1e-12));
}
