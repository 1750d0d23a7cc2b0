// The expression blocks (blocks/expression_blocks.h), as the other families are tested: ports
// and widths, feedthrough per input, outputs for given inputs and state, parameter errors
// pinned as text, and runs against exact answers computed here another way.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "expression_blocks.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;
using blocks::Fcn;
using blocks::ODE;

namespace {

std::string error_of(const std::string& body) {
  return compile_error(diagram(body));
}

// `block` (named b, two scalar inputs u1, u2) with its output fed back to u2 and a constant
// on u1: the number of algebraic loops the compiler finds.
std::size_t loops_through_u2(const std::string& block) {
  return compile_text(diagram(R"(<block type="Constant" name="r" value="1"/>)" + block + R"(
    <connect from="r" to="b.u1"/><connect from="b" to="b.u2"/>)"))
      .algebraic_loops.size();
}

}  // namespace

// --- Fcn ----------------------------------------------------------------------------------

TEST_CASE("Fcn: ports, widths and feedthrough per input", "[blocks][fcn]") {
  const CompiledModel m = compile_text(diagram(R"X(<block type="Constant" name="a" value="1"/>
    <block type="Constant" name="v" value="1, 2, 3"/>
    <block type="Fcn" name="two" inputs="2" expression="sin(u1)*2; u1 + 1, min(u1, 3)"/>
    <block type="Fcn" name="vec" expression="u1*u3 - u"/>
    <connect from="a" to="two.u1"/><connect from="a" to="two.2"/><connect from="v" to="vec"/>)X"));
  const Block& two = *block_named(m, "two").block;
  REQUIRE(two.inputs().size() == 2);
  CHECK(two.inputs()[0].name == "u1");
  CHECK(two.inputs()[1].name == "u2");
  CHECK(two.inputs()[0].width == 1);
  CHECK(two.inputs()[1].width == 1);
  REQUIRE(two.outputs().size() == 1);
  CHECK(two.outputs()[0].width == 3);  // ';' and ',' both separate; min(u1, 3) is one
  CHECK(two.inputs()[0].feedthrough == Feedthrough::kDirect);
  CHECK(two.inputs()[1].feedthrough == Feedthrough::kNone);  // named nowhere
  const Block& vec = *block_named(m, "vec").block;
  REQUIRE(vec.inputs().size() == 1);
  CHECK(vec.inputs()[0].name == "u");
  CHECK(block_named(m, "vec").inputs[0].width == 3);  // its driver's
  CHECK(block_named(m, "vec").outputs[0].width == 1);
  CHECK(block_named(m, "two").outputs[0].width == 3);

  // An output not naming an input is no algebraic loop through it; one naming it is.
  CHECK(loops_through_u2(R"(<block type="Fcn" name="b" inputs="2" expression="2*u1"/>)") == 0);
  CHECK(loops_through_u2(R"(<block type="Fcn" name="b" inputs="2" expression="1 - u2/2"/>)") == 1);
  // The loop that compiles without one runs: y = 2*u1 = 2 throughout.
  const Table t = run_text(diagram(R"(<block type="Constant" name="r" value="1"/>
    <block type="Fcn" name="b" inputs="2" expression="2*u1"/>
    <connect from="r" to="b.u1"/><connect from="b" to="b.u2"/><log signal="b"/>)"));
  // No state, no sample time: rows at the start and the stop only. An empty log passes nothing.
  REQUIRE(t.column("b").size() == 2);
  for (double y : t.column("b")) CHECK(y == 2);
}

TEST_CASE("Fcn: outputs for given inputs", "[blocks][fcn]") {
  Fcn f("sin(u1)*u2 + 2; max(u1, u2); u1 > u2 ? 10 : -10, u2^2 - pi", 2);
  BlockHarness h(f, {1, 1});
  h.set_input(0, {0.5});
  h.set_input(1, {-3});
  h.output();
  CHECK(h.value(0, 0) == std::sin(0.5) * -3 + 2);
  CHECK(h.value(0, 1) == 0.5);
  CHECK(h.value(0, 2) == 10);
  CHECK(h.value(0, 3) == 9 - 3.14159265358979323846);
  h.set_input(0, {-7});
  h.output();  // the same compiled expressions, new inputs
  CHECK(h.value(0, 0) == std::sin(-7.0) * -3 + 2);
  CHECK(h.value(0, 1) == -3);
  CHECK(h.value(0, 2) == -10);

  // One input: its elements are u1, u2, ...; u is u1.
  Fcn g("u1*u3 - u", 1);
  BlockHarness v(g, {3});
  v.set_input(0, {2, 100, 5});
  v.output();
  CHECK(v.value(0) == 8);

  // A constant expression reads no input.
  Fcn c("2^10", 1);
  CHECK(c.inputs()[0].feedthrough == Feedthrough::kNone);
  BlockHarness k(c, {1});
  k.output();
  CHECK(k.value(0) == 1024);
}

TEST_CASE("Fcn: against its closed form over a run", "[blocks][fcn]") {
  const Table t = run_text(diagram(R"(<block type="Clock" name="clock"/>
    <block type="Sine" name="s" frequency="0.5"/>
    <block type="Fcn" name="f" inputs="2" expression="exp(-u1)*sin(3*u1) + u2; u1^2"/>
    <connect from="clock" to="f.u1"/><connect from="s" to="f.u2"/><log signal="f"/>)",
                                   R"(<simulation stop="2" step="0.01"/>)"));
  const std::vector<double> times = t.times();
  REQUIRE(times.size() == 201);
  std::vector<double> first, second;
  for (double time : times) {
    first.push_back(std::exp(-time) * std::sin(3 * time) +
                    std::sin(2 * 3.14159265358979323846 * 0.5 * time));
    second.push_back(time * time);
  }
  // Measured: 0 and 0 (muParser's exp, sin and ^2 are the C library's, the Sine computes as
  // above).
  CHECK(max_difference(t.column("f[0]"), first) < 1e-15);
  CHECK(max_difference(t.column("f[1]"), second) < 1e-15);
}

TEST_CASE("Fcn: parameter errors, each at the block's line", "[blocks][fcn][errors]") {
  const std::string at = "test.xml:3: error: block 'f' (Fcn): ";
  const auto fcn = [](const std::string& attributes) {
    return error_of(R"(<block type="Fcn" name="f" )" + attributes + "/>");
  };
  CHECK(fcn(R"(inputs="2" expression="sin(u1")") ==
        at + "parameter 'expression': cannot read 'sin(u1': Missing parenthesis");
  CHECK(fcn(R"(inputs="2" expression="sin(u1)*u2 + k")") ==
        at + "parameter 'expression': unknown name 'k' in 'sin(u1)*u2 + k' (a Fcn's expressions "
             "name u1, u2, the diagram's parameters, pi and numbers)");
  CHECK(fcn(R"(inputs="2" expression="sin(u1)*uu2")") ==
        at + "parameter 'expression': unknown name 'uu2' in 'sin(u1)*uu2'; did you mean 'u2'? (a "
             "Fcn's expressions name u1, u2, the diagram's parameters, pi and numbers)");
  CHECK(fcn(R"(inputs="2" expression="u1 + u3")") ==
        at + "parameter 'expression': 'u3' in 'u1 + u3': the block has 2 inputs (u1, u2)");
  CHECK(fcn(R"(expression="u1 = 2")") ==
        at + "parameter 'expression': 'u1 = 2' assigns with '='; an expression only computes a "
             "value (compare with '==')");
  CHECK(fcn(R"(expression="u1;; 2")") ==
        at + "parameter 'expression': expression 2 of 'u1;; 2' is empty");
  CHECK(fcn(R"(expression="")") == at + "parameter 'expression': expression 1 of '' is empty");
  CHECK(fcn(R"(inputs="0")") == at + "inputs is 0; it must be a whole number from 1 to 65536");
  CHECK(fcn(R"(inputs="1.5")") == at + "inputs is 1.5; it must be a whole number from 1 to 65536");
  // One input: the elements named must be there once its width is known.
  CHECK(error_of(R"(<block type="Constant" name="v" value="1, 2"/>
    <block type="Fcn" name="f" expression="u1 + u3"/><connect from="v" to="f"/>)") ==
        "test.xml:4: error: block 'f' (Fcn): parameter 'expression' names u3, but input 'u' "
        "has 2 elements");
}

// --- ODE ----------------------------------------------------------------------------------

TEST_CASE("ODE: ports, widths and feedthrough per input", "[blocks][ode]") {
  const CompiledModel m = compile_text(diagram(R"(<block type="Constant" name="a" value="1"/>
    <block type="ODE" name="free" states="2" initial="1, 0" derivatives="x2; -x1"/>
    <block type="ODE" name="driven" states="2" inputs="2" derivatives="x2 + u1; -x1"
           outputs="x1 + u2; x2; t"/>
    <connect from="a" to="driven.u1"/><connect from="a" to="driven.u2"/>)"));
  const CompiledBlock& free = block_named(m, "free");
  CHECK(free.continuous_size == 2);
  CHECK(free.block->inputs().empty());
  REQUIRE(free.block->outputs().size() == 1);
  CHECK(free.block->outputs()[0].width == 2);
  CHECK(free.block->outputs()[0].state == 0);  // y = x: the state itself
  const CompiledBlock& driven = block_named(m, "driven");
  REQUIRE(driven.block->inputs().size() == 2);
  CHECK(driven.block->outputs()[0].width == 3);
  CHECK(driven.block->outputs()[0].state == kNotState);
  // u1 reaches only the derivatives, u2 the outputs.
  CHECK(driven.block->inputs()[0].feedthrough == Feedthrough::kNone);
  CHECK(driven.block->inputs()[1].feedthrough == Feedthrough::kDirect);

  const auto loops = [](const std::string& outputs) {
    return loops_through_u2(R"(<block type="ODE" name="b" states="1" inputs="2"
        derivatives="-x1 + u1 + u2" outputs=")" +
                            outputs + R"("/>)");
  };
  CHECK(loops("x1") == 0);
  CHECK(loops("x1 + u1") == 0);
  CHECK(loops("x1 - u2/2") == 1);
}

TEST_CASE("ODE: derivatives and outputs for given state, inputs and time", "[blocks][ode]") {
  ODE vdp(2, Eigen::Vector2d(2, 0), "x2; mu*(1 - x1^2)*x2 - x1 + u", "x1; x1*x2 + t", 1,
          {{"mu", 1.5}});
  BlockHarness h(vdp, {1});
  h.initialize();
  CHECK(h.continuous_state == std::vector<double>{2, 0});
  h.continuous_state = {0.5, -2};
  h.set_input(0, {0.25});
  h.output(3);
  h.derivatives(3);
  CHECK(h.value(0, 0) == 0.5);
  CHECK(h.value(0, 1) == 0.5 * -2 + 3);
  CHECK(h.derivative[0] == -2);
  CHECK(h.derivative[1] == 1.5 * (1 - 0.25) * -2 - 0.5 + 0.25);
  // One initial value for every state.
  ODE three(3, Eigen::VectorXd::Constant(1, 4), "x2; x3; -x1", "", 0);
  BlockHarness g(three, {});
  g.initialize();
  CHECK(g.continuous_state == std::vector<double>{4, 4, 4});
}

TEST_CASE("ODE: a linear 3-state system against the matrix exponential", "[blocks][ode]") {
  // x' = Ax + Bu for a constant u = 2, y = (x1 + x3, x2), from x(0) = (1, 0, -1).
  const Table t = run_text(diagram(R"(<block type="Constant" name="u" value="2"/>
    <block type="ODE" name="p" states="3" initial="1, 0, -1" inputs="1"
           derivatives="-0.5*x1 + 2*x2; -2*x1 - 0.5*x2 + u1; 0.3*x1 - 1.2*x3"
           outputs="x1 + x3; x2"/>
    <connect from="u" to="p"/><log signal="p"/>)",
                                   R"(<simulation stop="10" step="0.1" solver="dopri5"
                                       rtol="1e-10" atol="1e-12"/>)"));
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(4, 4);  // [A Bu; 0 0]
  M.topLeftCorner(3, 3) << -0.5, 2, 0, -2, -0.5, 0, 0.3, 0, -1.2;
  M(1, 3) = 2;
  std::vector<double> y1, y2;
  for (double time : t.times()) {
    const Eigen::Vector4d x = (Eigen::MatrixXd(M * time).exp() * Eigen::Vector4d(1, 0, -1, 1));
    y1.push_back(x[0] + x[2]);
    y2.push_back(x[1]);
  }
  REQUIRE(t.times().back() == 10);
  // Measured: 1.8e-11 and 1.6e-11 at rtol 1e-10.
  CHECK(max_difference(t.column("p[0]"), y1) < 5e-11);
  CHECK(max_difference(t.column("p[1]"), y2) < 5e-11);
}

TEST_CASE("ODE: the same numbers as the system hand-wired from Gain, Sum and Product",
          "[blocks][ode]") {
  const std::string simulation = R"(<simulation stop="5" step="0.001" solver="rk4"/>)";
  const Table ode = run_text(diagram(R"(
    <block type="ODE" name="x" states="3" initial="1, 0, 0.5"
           derivatives="-1.71*x1 + 0.43*x2 + 8.32*x3 + 0.0007; 1.71*x1 - 8.75*x2;
                        -10.03*x3 + 0.43*x1*x2 + 0.035"/>
    <log signal="x"/>)",
                                     simulation));
  const Table wired = run_text(diagram(R"(
    <block type="Integrator" name="x1" initial="1"/>
    <block type="Integrator" name="x2" initial="0"/>
    <block type="Integrator" name="x3" initial="0.5"/>
    <block type="Gain" name="a11" gain="-1.71"/><block type="Gain" name="a12" gain="0.43"/>
    <block type="Gain" name="a13" gain="8.32"/><block type="Constant" name="c1" value="0.0007"/>
    <block type="Sum" name="d1" signs="++++"/>
    <block type="Gain" name="a21" gain="1.71"/><block type="Gain" name="a22" gain="-8.75"/>
    <block type="Sum" name="d2" signs="++"/>
    <block type="Gain" name="a33" gain="-10.03"/><block type="Product" name="x1x2"/>
    <block type="Gain" name="b3" gain="0.43"/><block type="Constant" name="c3" value="0.035"/>
    <block type="Sum" name="d3" signs="+++"/>
    <connect from="x1" to="a11"/><connect from="x2" to="a12"/><connect from="x3" to="a13"/>
    <connect from="a11" to="d1.1"/><connect from="a12" to="d1.2"/><connect from="a13" to="d1.3"/>
    <connect from="c1" to="d1.4"/><connect from="d1" to="x1"/>
    <connect from="x1" to="a21"/><connect from="x2" to="a22"/>
    <connect from="a21" to="d2.1"/><connect from="a22" to="d2.2"/><connect from="d2" to="x2"/>
    <connect from="x3" to="a33"/><connect from="x1" to="x1x2.1"/><connect from="x2" to="x1x2.2"/>
    <connect from="x1x2" to="b3"/><connect from="a33" to="d3.1"/><connect from="b3" to="d3.2"/>
    <connect from="c3" to="d3.3"/><connect from="d3" to="x3"/>
    <log signal="x1"/><log signal="x2"/><log signal="x3"/>)",
                                       simulation));
  REQUIRE(ode.times() == wired.times());
  REQUIRE(ode.times().back() == 5);
  // Measured: 0, 0 and 8.7e-19 (muParser's bytecode multiplies 0.43*x1*x2 in another order
  // than Product then Gain); a wrong coefficient would differ by far more than 1e-12.
  CHECK(max_difference(ode.column("x[0]"), wired.column("x1")) < 1e-12);
  CHECK(max_difference(ode.column("x[1]"), wired.column("x2")) < 1e-12);
  CHECK(max_difference(ode.column("x[2]"), wired.column("x3")) < 1e-12);
  CHECK(std::abs(ode.column("x[0]").back() - 1) > 0.1);  // the state moved
}

TEST_CASE("ODE: one compiled model run on two threads at once", "[blocks][ode]") {
  // The run-time methods are const: a compiled model may run on several threads at once,
  // and each ODE's parsers are its own, evaluated under its lock.
  const CompiledModel m = compile_text(diagram(R"(<block type="Sine" name="s"/>
    <block type="ODE" name="vdp" states="2" initial="2, 0" inputs="1"
           derivatives="x2; 2*(1 - x1^2)*x2 - x1 + u" outputs="x1; x2*x1"/>
    <connect from="s" to="vdp"/><log signal="vdp"/>)",
                                               R"(<simulation stop="20" step="0.001"/>)"));
  const std::string alone = run(m).csv;
  std::string first, second;
  std::thread other([&] { first = run(m).csv; });
  second = run(m).csv;
  other.join();
  CHECK(first == alone);
  CHECK(second == alone);
}

TEST_CASE("ODE: parameter errors, each at the block's line", "[blocks][ode][errors]") {
  const std::string at = "test.xml:3: error: block 'p' (ODE): ";
  const auto ode = [](const std::string& attributes) {
    return error_of(R"(<block type="ODE" name="p" )" + attributes + "/>");
  };
  CHECK(ode(R"(states="3" derivatives="x2; -x1")") ==
        at + "derivatives has 2 expressions, but the block has 3 states: give one per state, "
             "separated by ';'");
  CHECK(ode(R"(states="2" derivatives="x2; -x3")") ==
        at + "parameter 'derivatives': 'x3' in 'x2; -x3': the block has 2 states (x1, x2)");
  CHECK(ode(R"(states="2" initial="1, 2, 3" derivatives="x2; -x1")") ==
        at + "initial has 3 elements, but the block has 2 states: give one value, or 2");
  CHECK(ode(R"(states="2" derivatives="x2; -x1" outputs="x1 + u1")") ==
        at + "parameter 'outputs': unknown name 'u1' in 'x1 + u1'; did you mean 'x1'? (an ODE's "
             "expressions name x1, x2, t, the diagram's parameters, pi and numbers)");
  CHECK(ode(R"(states="1" derivatives="-x1 + k*u2" inputs="2")") ==
        at + "parameter 'derivatives': unknown name 'k' in '-x1 + k*u2'; did you mean 't'? (an "
             "ODE's expressions name x1, u1, u2, t, the diagram's parameters, pi and numbers)");
  CHECK(ode(R"(states="0")") == at + "states is 0; it must be a whole number from 1 to 65536");
  CHECK(ode(R"(derivatives="-x1 +")") ==
        at + "parameter 'derivatives': cannot read '-x1 +': Unexpected end of expression at "
             "position 6");
  CHECK(error_of(R"(<block type="Constant" name="v" value="1, 2"/>
    <block type="ODE" name="p" inputs="1" derivatives="-x1 + u2" outputs="x1*u3"/>
    <connect from="v" to="p"/>)") ==
        "test.xml:4: error: block 'p' (ODE): parameter 'outputs' names u3, but input 'u' has 2 "
        "elements");
}

TEST_CASE("Fcn and ODE name the diagram's parameters, and --set reaches inside them",
          "[blocks][fcn][ode]") {
  // y = k*u1 + off; x' = -a*x, x(0) = 1: x(1) = exp(-a).
  const std::string body = R"(
    <parameters>
      <parameter name="k" value="3"/><parameter name="off" value="0.5"/>
      <parameter name="a" value="2"/><parameter name="x1" value="100"/>
    </parameters>
    <block type="Constant" name="c" value="2"/>
    <block type="Fcn" name="f" expression="k*u1 + off"/>
    <block type="ODE" name="p" initial="1" derivatives="-a*x1"/>
    <connect from="c" to="f"/>
    <log signal="f" name="f"/><log signal="p" name="x"/>)";
  const std::string simulation =
      R"(<simulation stop="1" solver="dopri5" rtol="1e-11" atol="1e-13"/>)";
  const Table t = run_text(diagram(body, simulation));
  CHECK(t.column("f").back() == 6.5);
  // The state x1 hides the parameter of the same name.
  CHECK(std::abs(t.column("x").back() - std::exp(-2.0)) < 1e-10);
  CompileOptions options;
  options.parameter_overrides = {{"k", "10"}, {"a", "1"}};
  const Table set = run_text(diagram(body, simulation), options);
  CHECK(set.column("f").back() == 20.5);
  CHECK(std::abs(set.column("x").back() - std::exp(-1.0)) < 1e-10);
}
