// Feedthrough per output and algebraic loops (#20 §1, §2): a loop that only exists at block
// level is none; a true one is solved by Newton's method, or refused on request with its
// cycle named.
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Dense>

#include "blockflow/diagram.h"
#include "library.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// x' = u - x. Output "direct" = 2 u (depends on u); output "state" = x, from the state only:
// computed by output() (Computed) or read where the state is (a state output).
template <bool Computed>
class TwoOutputs final : public Block {
 public:
  TwoOutputs() {
    declare_input("u", 1);
    declare_output("direct", 1);
    if (Computed) {
      declare_output("state", 1, DependsOn::nothing());
    } else {
      declare_state_output("state", 0, 1);
    }
    declare_sample_time(SampleTime::continuous());
  }
  void configure(Configuration& config) override { config.set_continuous_state_size(1); }
  void output(Context& c) const override {
    c.output_value(0) = 2 * c.input_value(0);
    if (Computed) c.output_value(1) = c.continuous_state()[0];
  }
  void derivatives(Context& c) const override {
    c.derivatives()[0] = c.input_value(0) - c.continuous_state()[0];
  }
};

// y = u, but it throws for u > 0.5: a block's fault inside a loop.
class Throws final : public Block {
 public:
  Throws() {
    declare_input("u");
    declare_output("y");
  }
  void output(Context& c) const override {
    if (c.input_value(0) > 0.5) throw std::runtime_error("too large");
    c.output(0) = c.input(0);
  }
};

// Declares that its output depends on input `Index`, which it does not have.
template <int Index>
class DependsOnMissing final : public Block {
 public:
  DependsOnMissing() {
    declare_input("u", 1);
    declare_output("y", 1, DependsOn::inputs({Index}));
  }
  void output(Context& context) const override { context.output(0)[0] = context.input(0)[0]; }
};

BlockRegistry with_test_blocks() {
  BlockRegistry registry = builtin_registry();
  add_test_block<TwoOutputs<true>>(registry, "TwoOutputs");
  add_test_block<TwoOutputs<false>>(registry, "TwoOutputsStateOutput");
  add_test_block<Throws>(registry, "Throws");
  add_test_block<DependsOnMissing<1>>(registry, "PastTheInputs");
  add_test_block<DependsOnMissing<-1>>(registry, "BeforeTheInputs");
  return registry;
}

CompiledModel compile_xml(const std::string& xml, const CompileOptions& options = {}) {
  return compile(load_diagram_text(xml, "test.xml"), with_test_blocks(), options);
}

std::string error_of(const std::string& xml, const CompileOptions& options = {}) {
  return diagram_error([&] { compile_xml(xml, options); });
}

// u = 1 + k · (the block's `port`), with x' = u - x.
std::string fed_back(const std::string& type, const std::string& port, double k) {
  return diagram(R"(
    <block type="Constant" name="one" value="1"/>
    <block type="Sum" name="sum" signs="++"/>
    <block type=")" + type +
                     R"(" name="two"/>
    <block type="Gain" name="k" gain=")" +
                     std::to_string(k) + R"("/>
    <connect from="one" to="sum.1"/>
    <connect from="sum" to="two"/>
    <connect from="two.)" +
                     port + R"(" to="k"/>
    <connect from="k" to="sum.2"/>
    <log signal="two.direct" name="direct"/>
    <log signal="two.state" name="x"/>)",
                 R"(<simulation stop="2" step="1e-3"/>)");
}

}  // namespace

TEST_CASE("a state-only output fed back to its own block's input is no loop", "[loops]") {
  // u = 1 + x/2, x' = u - x = 1 - x/2: x = 2 (1 - exp(-t/2)); direct = 2u = 2 + x.
  for (const char* type : {"TwoOutputs", "TwoOutputsStateOutput"}) {
    INFO(type);
    const CompiledModel m = compile_xml(fed_back(type, "state", 0.5));
    CHECK(m.algebraic_loops.empty());
    CHECK(m.warnings.empty());
    const Table t = run(m);
    const std::vector<double> time = t.times(), x = t.column("x"), direct = t.column("direct");
    for (std::size_t i = 0; i < time.size(); ++i) {
      const double exact = 2 * (1 - std::exp(-time[i] / 2));
      REQUIRE(x[i] == Approx(exact).margin(1e-12));
      REQUIRE(direct[i] == Approx(2 + exact).margin(1e-12));
    }
  }
}

TEST_CASE("the direct output fed back is a loop: refused in cycle order or solved", "[loops]") {
  CompileOptions refuse;
  refuse.algebraic_loops = "error";
  CHECK(error_of(fed_back("TwoOutputs", "direct", 0.25), refuse) ==
        "test.xml:5: error: algebraic loop sum.y → two.u → two.direct → k.u → k.y → sum.2: "
        "each output depends directly on the input before it; break it with a block whose "
        "output depends on its state only (a delay, an integrator), or let it be solved "
        "(algebraic_loops=\"solve\")");
  // u = 1 + 0.25 · 2u: u = 2, direct = 4; x' = 2 - x.
  const CompiledModel m = compile_xml(fed_back("TwoOutputs", "direct", 0.25));
  REQUIRE(m.algebraic_loops.size() == 1);
  CHECK(m.algebraic_loops[0].elements == 1);
  const Table t = run(m);
  const std::vector<double> time = t.times(), x = t.column("x"), direct = t.column("direct");
  for (std::size_t i = 0; i < time.size(); ++i) {
    REQUIRE(direct[i] == Approx(4).margin(1e-12));
    REQUIRE(x[i] == Approx(2 * (1 - std::exp(-time[i]))).margin(1e-11));
  }
  CHECK(t.summary.algebraic_solves > 0);
  CHECK(t.summary.newton_iterations > 0);
}

TEST_CASE("y = 1 - y/2 is solved to 2/3, with one warning per loop", "[loops]") {
  const std::string xml = diagram(R"(
    <block type="Constant" name="one" value="1"/>
    <block type="Sum" name="loop_sum" signs="+-"/>
    <block type="Gain" name="loop_gain" gain="0.5"/>
    <connect from="one" to="loop_sum.1"/>
    <connect from="loop_sum" to="loop_gain"/>
    <connect from="loop_gain" to="loop_sum.2"/>
    <log signal="loop_sum" name="y"/>)");
  const CompiledModel m = compile_xml(xml);
  REQUIRE(m.warnings.size() == 1);
  CHECK(m.warnings[0].where.to_string() == "test.xml:5");
  CHECK(m.warnings[0].message ==
        "algebraic loop through 'loop_sum', 'loop_gain' (1 signal element) solved by Newton's "
        "method");
  const Table t = run(m);
  for (double y : t.column("y")) REQUIRE(std::abs(y - 2.0 / 3) <= 1e-12);
  // A constant loop: solved once, at the start.
  CHECK(t.summary.algebraic_solves == 1);

  CompileOptions refuse;
  refuse.algebraic_loops = "error";
  CHECK(error_of(xml, refuse) ==
        "test.xml:5: error: algebraic loop loop_sum.y → loop_gain.u → loop_gain.y → loop_sum.2: "
        "each output depends directly on the input before it; break it with a block whose "
        "output depends on its state only (a delay, an integrator), or let it be solved "
        "(algebraic_loops=\"solve\")");
  CHECK(error_of(diagram(R"(<block type="Constant" name="one"/>)",
                         R"(<simulation algebraic_loops="sometimes"/>)")) ==
        "test.xml:2: error: algebraic_loops is 'solve' or 'error', not 'sometimes'");
}

TEST_CASE("a nonlinear loop y = 1 - y^2/2 is solved to sqrt(3) - 1", "[loops]") {
  const Table t = run(compile_xml(diagram(R"(
    <block type="Constant" name="one" value="1"/>
    <block type="Sum" name="y" signs="+-"/>
    <block type="Product" name="square" ops="**"/>
    <block type="Gain" name="half" gain="0.5"/>
    <connect from="one" to="y.1"/>
    <connect from="y" to="square.1"/>
    <connect from="y" to="square.2"/>
    <connect from="square" to="half"/>
    <connect from="half" to="y.2"/>
    <log signal="y" name="y"/>)")));
  for (double y : t.column("y")) REQUIRE(std::abs(y - (std::sqrt(3.0) - 1)) <= 1e-12);
}

TEST_CASE("a time-varying nonlinear loop follows its root, and fails where none is left",
          "[loops]") {
  // e = s - e²/2, s = sin(2πt): e = sqrt(1 + 2s) - 1 while s >= -1/2.
  auto sine_loop = [](const std::string& stop) {
    return diagram(R"(
    <block type="Sine" name="s"/>
    <block type="Sum" name="e" signs="+-"/>
    <block type="Product" name="square" ops="**"/>
    <block type="Gain" name="half" gain="0.5"/>
    <connect from="s" to="e.1"/>
    <connect from="e" to="square.1"/>
    <connect from="e" to="square.2"/>
    <connect from="square" to="half"/>
    <connect from="half" to="e.2"/>
    <log signal="e" name="e"/>)",
                   R"(<simulation stop=")" + stop + R"(" step="0.01"/>)");
  };
  const std::string xml = sine_loop("0.5");
  const Table t = run(compile_xml(xml));
  const std::vector<double> time = t.times(), e = t.column("e");
  REQUIRE(time.size() == 51);
  for (std::size_t i = 0; i < time.size(); ++i) {
    REQUIRE(std::abs(e[i] - (std::sqrt(1 + 2 * std::sin(2 * M_PI * time[i])) - 1)) <= 1e-12);
  }
  // From t = 7/12 on, s < -1/2: no root.
  const CompiledModel beyond = compile_xml(sine_loop("1"));
  const std::string error = run_failure(beyond).what();
  INFO(error);
  CHECK(
      error.starts_with("test.xml:5: error: algebraic loop through 'e', 'square', 'half' did "
                        "not converge at t = 0.58999999999999997: residual "));
  CHECK(
      error.ends_with(" after 50 Newton iterations (algebraic_tolerance 1e-12, "
                      "algebraic_iterations 50)"));
}

TEST_CASE("a vector loop of width 3 through a matrix gain", "[loops]") {
  // y = c - K y: y = (I + K)^-1 c.
  const CompiledModel m = compile_xml(diagram(R"(
    <block type="Constant" name="c" value="1, 2, 3"/>
    <block type="Sum" name="y" signs="+-"/>
    <block type="Gain" name="K" gain="0.5, 0.1, 0; 0, 0.5, 0.1; 0.1, 0, 0.5"/>
    <connect from="c" to="y.1"/>
    <connect from="y" to="K"/>
    <connect from="K" to="y.2"/>
    <log signal="y" name="y"/>)"));
  REQUIRE(m.algebraic_loops.size() == 1);
  CHECK(m.algebraic_loops[0].elements == 3);
  Eigen::Matrix3d k;
  k << 0.5, 0.1, 0, 0, 0.5, 0.1, 0.1, 0, 0.5;
  const Eigen::Vector3d exact =
      (Eigen::Matrix3d::Identity() + k).lu().solve(Eigen::Vector3d(1, 2, 3));
  const Table t = run(m);
  for (int i = 0; i < 3; ++i) {
    for (double y : t.column("y[" + std::to_string(i) + "]")) {
      REQUIRE(std::abs(y - exact[i]) <= 1e-12);
    }
  }
}

TEST_CASE("a loop inside a subsystem, and one through a subsystem's ports", "[loops]") {
  const CompiledModel m = compile_xml(diagram(R"(
    <subsystem name="inner">
      <block type="Constant" name="one" value="1"/>
      <block type="Sum" name="y" signs="+-"/>
      <block type="Gain" name="g" gain="0.5"/>
      <outport name="out"/>
      <connect from="one" to="y.1"/>
      <connect from="y" to="g"/>
      <connect from="g" to="y.2"/>
      <connect from="y" to="out"/>
    </subsystem>
    <subsystem name="half">
      <inport name="u"/>
      <outport name="y"/>
      <block type="Gain" name="g" gain="0.5"/>
      <connect from="u" to="g"/>
      <connect from="g" to="y"/>
    </subsystem>
    <block type="Sum" name="z" signs="+-"/>
    <connect from="inner.out" to="z.1"/>
    <connect from="z" to="half.u"/>
    <connect from="half.y" to="z.2"/>
    <log signal="inner.out" name="y"/>
    <log signal="z" name="z"/>)"));
  REQUIRE(m.warnings.size() == 2);
  CHECK(m.warnings[0].where.to_string() == "test.xml:6");
  CHECK(m.warnings[0].message ==
        "algebraic loop through 'inner.y', 'inner.g' (1 signal element) solved by Newton's "
        "method");
  CHECK(m.warnings[1].where.to_string() == "test.xml:17");
  CHECK(m.warnings[1].message ==
        "algebraic loop through 'half.g', 'z' (1 signal element) solved by Newton's method");
  const Table t = run(m);
  for (double y : t.column("y")) REQUIRE(std::abs(y - 2.0 / 3) <= 1e-12);
  for (double z : t.column("z")) REQUIRE(std::abs(z - 4.0 / 9) <= 1e-12);
}

TEST_CASE("a loop through a paper block: the LuGre friction's direct path", "[loops]") {
  // v = 1 - k F(v): every row satisfies it, and at t = 0 (z = 0) F = (σ1 + σ2) v.
  const Table t = run(compile_xml(diagram(R"(
    <block type="Constant" name="one" value="1"/>
    <block type="Sum" name="v" signs="+-"/>
    <block type="LuGreFriction" name="friction"/>
    <block type="Gain" name="k" gain="0.1"/>
    <connect from="one" to="v.1"/>
    <connect from="v" to="friction"/>
    <connect from="friction" to="k"/>
    <connect from="k" to="v.2"/>
    <log signal="v" name="v"/>
    <log signal="friction" name="F"/>)",
                                          R"(<simulation stop="0.1" step="1e-4"/>)")));
  const std::vector<double> v = t.column("v"), f = t.column("F");
  CHECK(std::abs(v[0] - 1 / (1 + 0.1 * (2.5 + 0.02))) <= 1e-12);
  for (std::size_t i = 0; i < v.size(); ++i) REQUIRE(std::abs(v[i] + 0.1 * f[i] - 1) <= 1e-12);
}

TEST_CASE("a loop without a solution fails the run, naming the loop", "[loops]") {
  // y = 1 + y.
  const std::string error = run_failure(compile_xml(diagram(R"(
    <block type="Constant" name="one" value="1"/>
    <block type="Sum" name="y" signs="++"/>
    <block type="Gain" name="same" gain="1"/>
    <connect from="one" to="y.1"/>
    <connect from="y" to="same"/>
    <connect from="same" to="y.2"/>)")))
                                .what();
  CHECK(error ==
        "test.xml:5: error: algebraic loop through 'y', 'same' has a singular Jacobian at t = 0: "
        "residual 1 after 0 Newton iterations (algebraic_tolerance 1e-12, algebraic_iterations "
        "50)");
}

TEST_CASE("two separate loops are both reported", "[loops]") {
  CompileOptions refuse;
  refuse.algebraic_loops = "error";
  const std::string error = error_of(diagram(R"(
    <block type="Gain" name="a" gain="0.5"/>
    <block type="Gain" name="b" gain="0.5"/>
    <block type="Gain" name="c" gain="0.5"/>
    <connect from="a" to="b"/>
    <connect from="b" to="a"/>
    <connect from="c" to="c"/>)"),
                                     refuse);
  CHECK(error ==
        "test.xml:4: error: algebraic loop a.y → b.u → b.y → a.u: each output depends directly "
        "on the input before it; break it with a block whose output depends on its state only "
        "(a delay, an integrator), or let it be solved (algebraic_loops=\"solve\")\n"
        "test.xml:6: error: algebraic loop c.y → c.u: each output depends directly on the input "
        "before it; break it with a block whose output depends on its state only (a delay, an "
        "integrator), or let it be solved (algebraic_loops=\"solve\")");
}

TEST_CASE("a loop of 300 blocks is one call: solved once per evaluation", "[loops]") {
  // y = 1 - y/2 through a chain of 300 unit gains and one half.
  std::string body = R"(<block type="Constant" name="one" value="1"/>
    <block type="Sum" name="y" signs="+-"/><block type="Gain" name="half" gain="0.5"/>
    <connect from="one" to="y.1"/><connect from="y" to="g0"/>)";
  for (int i = 0; i < 300; ++i) {
    body += "<block type=\"Gain\" name=\"g" + std::to_string(i) + "\" gain=\"1\"/>";
    if (i > 0) {
      body +=
          "<connect from=\"g" + std::to_string(i - 1) + "\" to=\"g" + std::to_string(i) + "\"/>";
    }
  }
  body += R"(<connect from="g299" to="half"/><connect from="half" to="y.2"/><log signal="y"/>)";
  const Table t = run(compile_xml(diagram(body)));
  CHECK(t.summary.algebraic_solves == 1);  // a constant loop, at the start
  for (double y : t.column("y")) REQUIRE(std::abs(y - 2.0 / 3) <= 1e-12);
}

TEST_CASE("a block that throws inside a loop is named, not the loop", "[loops]") {
  // y = 2 - y: the root, y = 1, is beyond what the block takes.
  const std::string error = run_failure(compile_xml(diagram(R"(
    <block type="Constant" name="one" value="2"/>
    <block type="Sum" name="y" signs="+-"/>
    <block type="Throws" name="picky"/>
    <connect from="one" to="y.1"/>
    <connect from="y" to="picky"/>
    <connect from="picky" to="y.2"/>)")))
                                .what();
  CHECK(error == "test.xml:6: error: block 'picky' (Throws, built-in) threw at t = 0: too large");
}

TEST_CASE("a loop of constants that fails at the start leaves a CSV with its header", "[loops]") {
  // Solved once, before the first row: the header is written before it.
  const Outcome outcome = run_outcome(compile_xml(diagram(R"(
    <block type="Constant" name="one" value="2"/>
    <block type="Sum" name="y" signs="+-"/>
    <block type="Throws" name="picky"/>
    <connect from="one" to="y.1"/>
    <connect from="y" to="picky"/>
    <connect from="picky" to="y.2"/>
    <log signal="y" name="y"/>)")),
                                      {});
  CHECK(outcome.error.find("threw at t = 0") != std::string::npos);
  CHECK(outcome.csv == "time,y\n");
}

TEST_CASE("an output that depends on an input the block lacks is refused, at the block",
          "[loops][errors]") {
  const auto error = [](const std::string& type) {
    return error_of(diagram(R"(
    <block type="Constant" name="one" value="1"/>
    <block type=")" + type + R"(" name="odd"/>
    <connect from="one" to="odd"/>)"));
  };
  CHECK(error("PastTheInputs") ==
        "test.xml:5: error: output 'y' of block 'odd' (PastTheInputs) "
        "depends on input 1, but the block has 1 inputs");
  CHECK(error("BeforeTheInputs") ==
        "test.xml:5: error: block 'odd' (BeforeTheInputs): output "
        "'y' depends on input -1, which cannot exist");
}
