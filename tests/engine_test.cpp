// The engine's scheduling: hit times, multi-rate hold, execution order, determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

TEST_CASE("10 s at 1 ms gives exactly 10 001 hits at t = k/1000", "[engine][rates]") {
  const Table t = run_text(diagram(R"(
    <block type="Constant" name="one" value="1"/>
    <block type="Sum" name="count" signs="++"/>
    <block type="UnitDelay" name="previous" sample_time="1e-3" initial="0"/>
    <connect from="one" to="count.1"/>
    <connect from="previous" to="count.2"/>
    <connect from="count" to="previous"/>
    <log signal="previous" name="hits_before"/>)",
                                   R"(<simulation stop="10"/>)"));
  const std::vector<double> time = t.times();
  REQUIRE(time.size() == 10001);
  for (std::size_t k = 0; k < time.size(); ++k) {
    REQUIRE(time[k] == static_cast<double>(k) / 1000);
    REQUIRE(t.column("hits_before")[k] == static_cast<double>(k));
  }
  CHECK(time.back() == 10.0);
}

TEST_CASE("two discrete rates and a continuous part: hits and holds", "[engine][rates]") {
  const Table t = run(compile_file(source_path("diagrams/examples/multirate.xml")));
  const std::vector<double> time = t.times(), fast = t.column("fast"), slow = t.column("slow"),
                            area = t.column("area");
  // Major steps: the 1 ms grid (101 points) and the 2.5 ms hits (41), 21 shared.
  REQUIRE(time.size() == 121);
  auto on_grid = [](double t, double period) {
    const double k = std::round(t / period);
    return std::abs(k * period - t) < 1e-12;
  };
  double last_fast = 0, fast_at_last_slow_hit = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    REQUIRE((on_grid(time[i], 1e-3) || on_grid(time[i], 2.5e-3)));
    if (on_grid(time[i], 1e-3)) {
      CHECK(fast[i] == Approx(std::sin(2 * M_PI * 5 * time[i])).margin(1e-15));
      last_fast = fast[i];
    } else {
      CHECK(fast[i] == last_fast);  // held between its hits
    }
    if (on_grid(time[i], 2.5e-3)) {
      // The delay shows the sample it took at its previous hit.
      CHECK(slow[i] == fast_at_last_slow_hit);
      fast_at_last_slow_hit = fast[i];
    } else {
      CHECK(slow[i] == slow[i - 1]);
    }
  }
  // The integral of the held 1 ms samples: exact for a piecewise-constant input.
  double expected = 0;
  for (std::size_t i = 1; i < time.size(); ++i) expected += fast[i - 1] * (time[i] - time[i - 1]);
  CHECK(area.back() == Approx(expected).epsilon(1e-12));
}

TEST_CASE("execution order follows direct feedthrough, not declaration order", "[engine][order]") {
  // Declared in reverse: the sink first, the source last.
  const CompiledModel m = compile_text(diagram(R"(
    <block type="Gain" name="third" gain="3"/>
    <block type="Gain" name="second" gain="2"/>
    <block type="Sine" name="first" frequency="1"/>
    <connect from="second" to="third"/>
    <connect from="first" to="second"/>
    <log signal="third" name="y"/>)"));
  std::vector<std::string> order;
  for (int b : m.execution_order) order.push_back(m.blocks[b].name);
  CHECK(order == std::vector<std::string>{"first", "second", "third"});

  const Table t = run(m);
  const std::vector<double> time = t.times(), y = t.column("y");
  for (std::size_t i = 0; i < time.size(); ++i) {
    REQUIRE(y[i] == Approx(6 * std::sin(2 * M_PI * time[i])).margin(1e-14));
  }
}

TEST_CASE("a delay in a loop breaks it: no algebraic loop, correct recursion", "[engine][order]") {
  // y(k) = 0.5 y(k-1) + 1, y(0) = 0  ->  y(k) = 2 (1 - 0.5^k)
  const Table t = run_text(diagram(R"(
    <block type="Sum" name="next" signs="++"/>
    <block type="Gain" name="half" gain="0.5"/>
    <block type="UnitDelay" name="y" sample_time="0.1"/>
    <block type="Constant" name="one" value="1"/>
    <connect from="y" to="half"/>
    <connect from="half" to="next.1"/>
    <connect from="one" to="next.2"/>
    <connect from="next" to="y"/>
    <log signal="y" name="y"/>)"));
  const std::vector<double> y = t.column("y");
  REQUIRE(y.size() == 11);
  for (std::size_t k = 0; k < y.size(); ++k) {
    CHECK(y[k] == Approx(2 * (1 - std::pow(0.5, k))).margin(1e-15));
  }
}

TEST_CASE("inherited sample times take the fastest driver", "[engine][rates]") {
  const CompiledModel m = compile_text(diagram(R"(
    <block type="Sine" name="s"/>
    <block type="ZeroOrderHold" name="a" sample_time="0.02"/>
    <block type="ZeroOrderHold" name="b" sample_time="0.01"/>
    <block type="Sum" name="both" signs="++"/>
    <block type="Gain" name="only_a" gain="2"/>
    <block type="Constant" name="c" value="3"/>
    <block type="Gain" name="from_constant" gain="2"/>
    <connect from="s" to="a"/>
    <connect from="s" to="b"/>
    <connect from="a" to="both.1"/>
    <connect from="b" to="both.2"/>
    <connect from="a" to="only_a"/>
    <connect from="c" to="from_constant"/>)"));
  auto sample_time = [&](const std::string& name) {
    for (const CompiledBlock& b : m.blocks) {
      if (b.name == name) return b.sample_time;
    }
    throw std::invalid_argument(name);
  };
  CHECK(sample_time("both") == SampleTime::discrete(0.01));
  CHECK(sample_time("only_a") == SampleTime::discrete(0.02));
  CHECK(sample_time("from_constant") == SampleTime::constant());
  REQUIRE(m.rates.size() == 2);
  CHECK(m.rates[0].period() == 0.01);  // fastest first
}

TEST_CASE("widths propagate through a loop and vectors work element-wise", "[engine][widths]") {
  // x' = -x for three states at once, with different initial values.
  const Table t = run_text(diagram(R"(
    <block type="Integrator" name="x" initial="1, 2, 3"/>
    <block type="Gain" name="minus" gain="-1"/>
    <connect from="x" to="minus"/>
    <connect from="minus" to="x"/>
    <log signal="x" name="x"/>)",
                                   R"(<simulation stop="1" step="1e-3"/>)"));
  REQUIRE(t.header == std::vector<std::string>{"time", "x[0]", "x[1]", "x[2]"});
  for (int i = 0; i < 3; ++i) {
    CHECK(t.column("x[" + std::to_string(i) + "]").back() ==
          Approx((i + 1) * std::exp(-1.0)).epsilon(1e-12));
  }
}

TEST_CASE("the same diagram gives byte-identical CSV on two runs", "[engine][determinism]") {
  const CompiledModel m = compile_file(source_path("diagrams/examples/multirate.xml"));
  const Table first = run(m);
  const Table second = run(m);  // the same compiled model, run again
  const Table third = run(compile_file(source_path("diagrams/examples/multirate.xml")));
  CHECK(first.csv == second.csv);
  CHECK(first.csv == third.csv);
  CHECK(first.csv.size() > 1000);
}

TEST_CASE("logs with 'every' sample their signal and leave other rows empty", "[engine][log]") {
  const Table t = run(compile_file(source_path("diagrams/examples/first_order.xml")));
  const std::vector<double> time = t.times(), y = t.column("y"), ys = t.column("y_sampled");
  REQUIRE(time.size() == 5001);
  int sampled = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (i % 10 == 0) {
      CHECK(ys[i] == y[i]);  // the hold samples y at its own hit
      ++sampled;
    } else {
      CHECK(std::isnan(ys[i]));
    }
  }
  CHECK(sampled == 501);
  // tau y' = 1 - y after the step at 0.1 s.
  CHECK(y.back() == Approx(1 - std::exp(-(5 - 0.1) / 0.5)).epsilon(1e-3));
}

TEST_CASE("a non-finite signal stops the run naming block, port and time", "[engine][errors]") {
  const CompiledModel m = compile_text(diagram(R"(
    <block type="Clock" name="t"/>
    <block type="Step" name="zero_after" time="0.5" before="1" after="0"/>
    <block type="Product" name="ratio" ops="*/"/>
    <connect from="t" to="ratio.1"/>
    <connect from="zero_after" to="ratio.2"/>
    <log signal="ratio" name="r"/>)"));
  const SimulationError e = run_failure(m);
  CHECK(std::string(e.what()) ==
        "test.xml:6: error: output 'y' of block 'ratio' (Product) is +Inf at t = 0.5");
  CHECK(e.time() == 0.5);
}

TEST_CASE("blocks free of feedthrough between them run in the order they are declared",
          "[engine][order]") {
  // Each block comes right after the blocks it reads with feedthrough; the rest keep the
  // file's order (a chain runs forwards through its blocks' memory).
  const CompiledModel m = compile_text(diagram(R"(
    <block type="Sine" name="u"/>
    <block type="Gain" name="g0" gain="1"/>
    <block type="Sum" name="s0" signs="+-"/>
    <block type="UnitDelay" name="d0" sample_time="0.01"/>
    <block type="Integrator" name="x0"/>
    <block type="Gain" name="g1" gain="1"/>
    <connect from="u" to="g0"/><connect from="g0" to="s0.1"/><connect from="d0" to="s0.2"/>
    <connect from="s0" to="d0"/><connect from="s0" to="x0"/><connect from="x0" to="g1"/>)"));
  std::vector<std::string> order;
  for (int b : m.execution_order) order.push_back(m.blocks[b].name);
  CHECK(order == std::vector<std::string>{"u", "g0", "d0", "s0", "x0", "g1"});
}
