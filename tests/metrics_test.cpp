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
  MetricAccumulator m(r, from, to, held);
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
  // The trapezoid of t^2 on [1, 2], h = 0.25: exact 7/3 plus h^2/6 = 2.34375.
  CHECK(m[1].value == Approx(2.34375).epsilon(1e-15));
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
        "(reductions: max, min, max_abs, mean, rms, final, iae, ise, itae)");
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
