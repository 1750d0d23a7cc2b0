// AlgebraicConstraint (blocks/algebraic.h) and the engine's algebraic outputs
// (Block::declare_algebraic_output): semi-explicit DAEs under every solver against their
// closed forms, vector and nonlinear constraints, and the faults.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// x' = -z with 0 = z - x^2, x(0) = 1: z = x^2, so x = 1/(1 + t).
const std::string kDae = R"(
  <block type="Integrator" name="x" initial="1"/>
  <block type="AlgebraicConstraint" name="z" initial_guess="0.5"/>
  <block type="Fcn" name="residual" inputs="2" expression="u1 - u2^2"/>
  <block type="Gain" name="minus" gain="-1"/>
  <connect from="z" to="residual.u1"/>
  <connect from="x" to="residual.u2"/>
  <connect from="residual" to="z"/>
  <connect from="z" to="minus"/>
  <connect from="minus" to="x"/>
  <log signal="x" name="x"/>
  <log signal="z" name="z"/>)";

}  // namespace

TEST_CASE("x' = -z with 0 = z - x^2 follows x = 1/(1 + t) under every kind of solver",
          "[algebraic]") {
  struct Case {
    const char* simulation;
    double tolerance;  // on x and z, from the solver's accuracy
  };
  for (const Case& c : {
           Case{R"(<simulation stop="2" solver="dopri5" rtol="1e-10" atol="1e-12"/>)", 1e-10},
           Case{R"(<simulation stop="2" solver="cvode" rtol="1e-8" atol="1e-10"/>)", 1e-6},
           Case{R"(<simulation stop="2" solver="rosenbrock23" rtol="1e-8" atol="1e-10"/>)", 1e-6},
           Case{R"(<simulation stop="2" solver="rk4" step="0.01"/>)", 1e-8},
           Case{R"(<simulation stop="2" solver="ida" rtol="1e-8" atol="1e-10"/>)", 1e-7},
       }) {
    INFO(c.simulation);
    const CompiledModel model = compile_text(diagram(kDae, c.simulation));
    CHECK(model.warnings.empty());  // the model's own constraint: no loop warning
    const Table t = run(model);
    const std::vector<double> time = t.times(), x = t.column("x"), z = t.column("z");
    for (std::size_t i = 0; i < time.size(); ++i) {
      const double exact = 1 / (1 + time[i]);
      REQUIRE(x[i] == Approx(exact).margin(c.tolerance));
      REQUIRE(z[i] == Approx(exact * exact).margin(c.tolerance));
    }
    CHECK(t.summary.algebraic_solves > 0);
  }
}

TEST_CASE("under ida the constraint's z is the DAE's algebraic variable, not solved inside steps",
          "[algebraic][ida]") {
  const auto solves_per_row = [](const char* solver) {
    const Table t = run_text(
        diagram(kDae, std::string(R"(<simulation stop="2" rtol="1e-8" atol="1e-10" solver=")") +
                          solver + R"("/>)"));
    return static_cast<double>(t.summary.algebraic_solves) / static_cast<double>(t.rows.size());
  };
  // ida: one Newton solve per major step (the row's outputs), none in its own evaluations;
  // cvode: one in every evaluation as well.
  CHECK(solves_per_row("ida") <= 1.01);  // measured 1.00
  CHECK(solves_per_row("cvode") > 2);    // measured 2.2
}

TEST_CASE("ida takes a loop inside a constraint's loop as algebraic variables too",
          "[algebraic][ida]") {
  // z's loop also holds a loop of its own, s = z + s/2, which no constraint breaks: under
  // ida both z and s are its algebraic variables; under another solver both are solved by
  // Newton's method. f = s - 1 = 0: s = 1, so z = 0.5.
  const std::string xml =
      diagram(R"(
    <block type="AlgebraicConstraint" name="z"/>
    <block type="Sum" name="s" signs="++"/>
    <block type="Gain" name="half" gain="0.5"/>
    <block type="Fcn" name="f" expression="u - 1"/>
    <connect from="z" to="s.1"/><connect from="s" to="half"/><connect from="half" to="s.2"/>
    <connect from="s" to="f"/><connect from="f" to="z"/>
    <block type="Integrator" name="x" initial="1"/><block type="Gain" name="k" gain="-1"/>
    <block type="Product" name="zx" ops="**"/>
    <connect from="z" to="zx.1"/><connect from="x" to="zx.2"/><connect from="zx" to="k"/>
    <connect from="k" to="x"/>
    <log signal="z"/><log signal="x"/>)",
              R"(<simulation stop="1" solver="ida" rtol="1e-9" atol="1e-12"/>)");
  const CompiledModel ida = compile_text(xml);
  REQUIRE(ida.algebraic_loops.size() == 1);
  CHECK(ida.algebraic_loops[0].algebraic_offset == 0);
  CHECK(ida.algebraic_size == 2);  // z and the cut of s's own loop
  REQUIRE(ida.warnings.size() == 1);
  CHECK_THAT(ida.warnings[0].message,
             Catch::EndsWith("(2 signal elements) integrated by ida as algebraic variables"));
  const Table t = run(ida);
  CHECK(t.column("z").back() == Approx(0.5).margin(1e-12));
  CHECK(t.column("x").back() == Approx(std::exp(-0.5)).epsilon(1e-7));  // x' = -z x
  CompileOptions dopri5;
  dopri5.solver = "dopri5";
  const CompiledModel newton = compile_text(xml, dopri5);
  CHECK(newton.algebraic_size == 0);
  CHECK(run(newton).column("z").back() == Approx(0.5).margin(1e-12));
  // algebraic_loops="error" names the inner loop no constraint breaks.
  dopri5.algebraic_loops = "error";
  CHECK_THAT(compile_error(xml, dopri5),
             Catch::StartsWith("test.xml:5: error: algebraic loop s.y → half.u → half.y → s.2: "
                               "each output depends directly on the input before it"));
}

TEST_CASE("under ida an algebraic loop is integrated, not solved inside steps",
          "[algebraic][ida]") {
  // s = x - s/2 (s = 2x/3), x' = -s: x = exp(-2t/3).
  const std::string body = R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="Sum" name="s" signs="+-"/><block type="Gain" name="half" gain="0.5"/>
    <block type="Gain" name="k" gain="-1"/>
    <connect from="x" to="s.1"/><connect from="s" to="half"/><connect from="half" to="s.2"/>
    <connect from="s" to="k"/><connect from="k" to="x"/>
    <log signal="x"/>)";
  for (const char* solver : {"ida", "cvode"}) {
    INFO(solver);
    const CompiledModel model = compile_text(
        diagram(body, std::string(R"(<simulation stop="3" rtol="1e-9" atol="1e-12" solver=")") +
                          solver + R"("/>)"));
    CHECK(model.algebraic_size == (std::string(solver) == "ida" ? 1 : 0));
    const Table t = run(model);
    CHECK(t.column("x").back() == Approx(std::exp(-2.0)).epsilon(1e-7));
    const double solves =
        static_cast<double>(t.summary.algebraic_solves) / static_cast<double>(t.rows.size());
    // ida: a Newton solve per row only; cvode: one in every evaluation too.
    if (std::string(solver) == "ida") {
      CHECK(solves <= 1.01);
    } else {
      CHECK(solves > 2);
    }
  }
}

TEST_CASE("under ida a constraint that no derivative reads, or a constant one, is still kept",
          "[algebraic][ida]") {
  // z = 2x with x' = -x, only logged; w = 3, a constant constraint, beside it.
  const Table t = run_text(diagram(R"(
    <block type="ODE" name="x" derivatives="-x1" initial="1"/>
    <block type="AlgebraicConstraint" name="z"/>
    <block type="Fcn" name="g" inputs="2" expression="u1 - 2*u2"/>
    <connect from="z" to="g.u1"/><connect from="x" to="g.u2"/><connect from="g" to="z"/>
    <block type="AlgebraicConstraint" name="w"/>
    <block type="Fcn" name="h" expression="u - 3"/>
    <connect from="w" to="h"/><connect from="h" to="w"/>
    <log signal="x"/><log signal="z"/><log signal="w"/>)",
                                   R"(<simulation stop="1" solver="ida" rtol="1e-8"/>)"));
  CHECK(t.column("x").back() == Approx(std::exp(-1.0)).margin(1e-6));
  CHECK(t.column("z").back() == Approx(2 * std::exp(-1.0)).margin(2e-6));
  CHECK(t.column("w").back() == Approx(3).margin(1e-12));
}

TEST_CASE(
    "a vector constraint solves A z = b, and a nonlinear one finds the root its guess "
    "is nearest",
    "[algebraic]") {
  // f = A z - b with A = [2 1; 1 3], b = (3, 5): z = (0.8, 1.4).
  const Table linear = run_text(diagram(R"(
    <block type="AlgebraicConstraint" name="z" initial_guess="0"/>
    <block type="Gain" name="A" gain="2, 1; 1, 3"/>
    <block type="Constant" name="b" value="3, 5"/>
    <block type="Sum" name="f" signs="+-"/>
    <connect from="z" to="A"/><connect from="A" to="f.1"/><connect from="b" to="f.2"/>
    <connect from="f" to="z"/>
    <log signal="z" name="z"/>)"));
  CHECK(linear.column("z[0]").back() == Approx(0.8).margin(1e-12));
  CHECK(linear.column("z[1]").back() == Approx(1.4).margin(1e-12));
  // f = z^2 - 4: from 1, z = 2; from -1, z = -2.
  for (double guess : {1.0, -1.0}) {
    const Table t = run_text(diagram(R"(
      <block type="AlgebraicConstraint" name="z" initial_guess=")" +
                                     std::to_string(guess) +
                                     R"("/>
      <block type="Fcn" name="f" expression="u^2 - 4"/>
      <connect from="z" to="f"/><connect from="f" to="z"/>
      <log signal="z" name="z"/>)"));
    CHECK(t.column("z").back() == Approx(2 * guess).margin(1e-12));
  }
}

TEST_CASE("an AlgebraicConstraint is refused where its input does not depend on its output",
          "[algebraic]") {
  // f = x^2 - x reads only the integrator fed by z: index 2.
  CHECK(compile_error(diagram(R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="AlgebraicConstraint" name="z"/>
    <block type="Fcn" name="f" expression="u^2 - u"/>
    <connect from="z" to="x"/><connect from="x" to="f"/><connect from="f" to="z"/>
    <log signal="x"/>)")) ==
        "test.xml:5: error: block 'z' (AlgebraicConstraint): its input 'f' does not depend on "
        "its output 'z' through direct feedthrough, so no value of 'z' can drive it to zero "
        "(through a state it would be a DAE of index 2 or more, which blockflow does not "
        "solve)");
  CHECK_THAT(compile_error(diagram(R"(
    <block type="AlgebraicConstraint" name="z" initial_guess="1, 2, 3"/>
    <block type="Gain" name="f" gain="2"/>
    <connect from="z" to="f"/><connect from="f" to="z"/>
    <log signal="z"/>)")),
             Catch::StartsWith("test.xml:4: error: ") &&
                 Catch::Contains("initial_guess has 3 values; z has 1 elements"));
}

TEST_CASE("algebraic_loops=\"error\" keeps a constraint's loop and refuses any other",
          "[algebraic]") {
  CompileOptions refuse;
  refuse.algebraic_loops = "error";
  CHECK_NOTHROW(compile_text(diagram(kDae), refuse));
  const std::string other = R"(
    <block type="Constant" name="one" value="1"/>
    <block type="Sum" name="s" signs="+-"/>
    <block type="Gain" name="g" gain="0.5"/>
    <connect from="one" to="s.1"/><connect from="s" to="g"/><connect from="g" to="s.2"/>
    <log signal="s"/>)";
  CHECK_THAT(
      compile_error(diagram(kDae + other), refuse),
      Catch::Contains("error: algebraic loop s.y → g.u → g.y → s.2") && !Catch::Contains("'z'"));
}

TEST_CASE("a constraint without a root fails the run at its time, naming the loop", "[algebraic]") {
  // f = z^2 + 1 - t has no real root before t = 1; from z = 1 Newton wanders.
  const SimulationError e = run_failure(compile_text(diagram(R"(
    <block type="AlgebraicConstraint" name="z" initial_guess="1"/>
    <block type="Clock" name="t"/>
    <block type="Fcn" name="f" inputs="2" expression="u1^2 + 1 - u2"/>
    <connect from="z" to="f.u1"/><connect from="t" to="f.u2"/><connect from="f" to="z"/>
    <log signal="z"/>)")));
  CHECK_THAT(std::string(e.what()),
             Catch::StartsWith("test.xml:4: error: algebraic loop through 'z', 'f' did not "
                               "converge at t = 0"));
}

TEST_CASE("a state that blows up through a constraint is reported as not finite, not singular",
          "[algebraic]") {
  // x' = z with z = -1000 x under rk4 at 10 ms: h λ = -10, far outside its stability.
  const SimulationError e =
      run_failure(compile_text(diagram(R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="AlgebraicConstraint" name="z"/>
    <block type="Fcn" name="g" inputs="2" expression="u1 + 1000*u2"/>
    <connect from="z" to="g.u1"/><connect from="x" to="g.u2"/><connect from="g" to="z"/>
    <connect from="z" to="x"/>
    <log signal="x"/>)",
                                       R"(<simulation stop="10" solver="rk4" step="0.01"/>)")));
  CHECK_THAT(std::string(e.what()),
             Catch::StartsWith("test.xml:5: error: algebraic loop through 'z', 'g' has a residual "
                               "that is not finite at t = "));
}
