// The model's Jacobian from its blocks' own partial derivatives (Block::jacobian,
// core/src/analytic_jacobian.h): every built-in block that gives them against central
// differences, the columns left to difference quotients, and a block's bad entry.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "analytic_jacobian.h"
#include "blockflow/diagram.h"
#include "library.h"
#include "run/executor.h"
#include "support.h"

void register_lag(blockflow::BlockRegistry& registry);  // examples/blocks/first_order_lag.cpp

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::vector<int> analytic_columns(const CompiledModel& model) {
  const detail::OutputStates reads = detail::output_state_dependence(model);
  const JacobianSparsity sparsity = detail::derivative_sparsity(model, reads);
  return detail::AnalyticJacobian(model, sparsity, reads).columns();
}

// The blocks' Jacobian at the start against central differences, entry by entry.
void check_against_differences(const CompiledModel& model) {
  const std::atomic<bool> stop{false};
  detail::Executor analytic(model, {}, stop), differenced(model, {}, stop);
  const std::vector<double> a = analytic.start_jacobian(true);
  const std::vector<double> d = differenced.start_jacobian(false);
  REQUIRE(a.size() == d.size());
  const int n = model.continuous_state_size;
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("row " << k % static_cast<std::size_t>(n) << ", column "
                << k / static_cast<std::size_t>(n));
    CHECK(a[k] == Approx(d[k]).epsilon(1e-7).margin(1e-8));
  }
}

// Every block that gives its partials, on paths from the states to the derivatives: the
// ODE, the Fcn, gains (number, vector, matrix), sums (signs, one sign), products (by
// element, of the elements), Mux, Demux, Selector, the transfer functions (strictly proper
// and with feedthrough), a MIMO state space with D, a vector integrator. No algebraic loop:
// the integrator, l1 and the ODE's derivatives break them.
const char* kEveryGivingBlock = R"xml(
    <block type="Integrator" name="i" initial="0.4, -0.3"/>
    <block type="Demux" name="d" outputs="2"/>
    <block type="Gain" name="g" gain="3"/>
    <block type="TransferFunction" name="l2" numerator="1, 2" denominator="1, 5"/>
    <block type="TransferFunction" name="l1" numerator="2" denominator="1, 3"/>
    <block type="Mux" name="m" inputs="2"/>
    <block type="ODE" name="p" states="2" initial="0.3, -0.7" inputs="1"
           derivatives="x2*u1; -sin(x1) - 0.5*x2*u2 + u1^2" outputs="x1*x2 + u2; exp(0.1*x1)"/>
    <block type="Gain" name="gm" gain="1, 2; 3, 4"/>
    <block type="Fcn" name="f" inputs="1" expression="2 + cos(u1); 3 + u2^2"/>
    <block type="Product" name="pr" ops="*/"/>
    <block type="Product" name="pp" ops="*"/>
    <block type="Gain" name="gv" gain="2, 3"/>
    <block type="Sum" name="s" signs="+-+"/>
    <block type="Selector" name="sel" indices="2, 1"/>
    <block type="StateSpace" name="ss" A="-1, 2; -3, -4" B="1, 0; 0, 1" C="1, 1" D="0.5, -1"
           initial="0.2, 0.1"/>
    <block type="Sum" name="one" signs="-"/>
    <block type="Mux" name="m2" inputs="2"/>
    <connect from="i" to="d"/><connect from="d.1" to="g"/><connect from="g" to="l2"/>
    <connect from="l2" to="m.1"/><connect from="l1" to="m.2"/><connect from="m" to="p"/>
    <connect from="p" to="gm"/><connect from="i" to="f"/>
    <connect from="gm" to="pr.1"/><connect from="f" to="pr.2"/><connect from="gm" to="pp"/>
    <connect from="d.2" to="gv"/>
    <connect from="pr" to="s.1"/><connect from="gv" to="s.2"/><connect from="pp" to="s.3"/>
    <connect from="s" to="sel"/><connect from="sel" to="ss"/><connect from="ss" to="l1"/>
    <connect from="ss" to="m2.1"/><connect from="p" to="one"/><connect from="one" to="m2.2"/>
    <connect from="m2" to="i"/>)xml";

}  // namespace

TEST_CASE("every built-in block that gives its partials agrees with central differences",
          "[solver][jacobian]") {
  const CompiledModel model = compile_text(diagram(kEveryGivingBlock));
  REQUIRE(model.continuous_state_size == 8);
  CHECK(analytic_columns(model).size() == 8);
  check_against_differences(model);
}

TEST_CASE("the example block of docs/writing-blocks.md gives its partials", "[solver][jacobian]") {
  BlockRegistry registry = builtin_registry();
  register_lag(registry);
  const CompiledModel model = compile(load_diagram_text(diagram(R"(
    <block type="FirstOrderLag" name="a" tau="0.5" initial="1"/>
    <block type="FirstOrderLag" name="b" tau="0.02"/>
    <block type="Gain" name="k" gain="-3"/>
    <connect from="a" to="b"/><connect from="b" to="k"/><connect from="k" to="a"/>)"),
                                                        "test.xml"),
                                      registry);
  CHECK(analytic_columns(model).size() == 2);
  check_against_differences(model);
}

TEST_CASE("a block without partials leaves the states it reads to difference quotients",
          "[solver][jacobian]") {
  // a reaches b's derivative through a Saturation (no partials): a's column is
  // differenced; b's (read by nothing) and c's (through a Gain) are the blocks'.
  const CompiledModel model = compile_text(diagram(R"(
    <block type="Integrator" name="a" initial="0.5"/><block type="Gain" name="ka" gain="-1"/>
    <block type="Saturation" name="sat" lower="-1" upper="1"/>
    <block type="Integrator" name="b"/>
    <block type="Integrator" name="c" initial="2"/><block type="Gain" name="kc" gain="-2"/>
    <connect from="a" to="ka"/><connect from="ka" to="a"/>
    <connect from="a" to="sat"/><connect from="sat" to="b"/>
    <connect from="c" to="kc"/><connect from="kc" to="c"/>)"));
  const int a = block_named(model, "a").continuous_offset;
  const int b = block_named(model, "b").continuous_offset;
  const int c = block_named(model, "c").continuous_offset;
  std::vector<int> expected{b, c};
  std::sort(expected.begin(), expected.end());
  CHECK(analytic_columns(model) == expected);
  CHECK(std::find(expected.begin(), expected.end(), a) == expected.end());
  check_against_differences(model);
}

TEST_CASE("an algebraic loop's blocks and a conditional subsystem's give no columns",
          "[solver][jacobian]") {
  const CompiledModel loop = compile_text(diagram(R"(
    <block type="Integrator" name="x" initial="1"/>
    <block type="Sum" name="e" signs="+-"/><block type="Gain" name="k" gain="0.5"/>
    <connect from="x" to="e.1"/><connect from="k" to="e.2"/><connect from="e" to="k"/>
    <connect from="e" to="x"/>)"));
  CHECK(analytic_columns(loop).empty());
  check_against_differences(loop);
}

namespace {

// One state, x' = u, and y = x computed by output(): y depends on no input, but its
// jacobian() says it does.
class BadPartials final : public Block {
 public:
  BadPartials() {
    declare_input("u");
    declare_output("y", 1, DependsOn::nothing());
    declare_sample_time(SampleTime::continuous());
  }
  void configure(Configuration& config) override {
    config.set_continuous_state_size(1);
    config.set_supplies_jacobian();
  }
  void output(Context& c) const override { c.output_value(0) = c.continuous_state()[0]; }
  void derivatives(Context& c) const override { c.derivatives()[0] = c.input_value(0); }
  bool jacobian(const Context&, BlockJacobian& jacobian) const override {
    jacobian.derivative_by_input(0, 0, 0, 1);
    jacobian.output_by_input(0, 0, 0, 0, 1);
    return true;
  }
};

// The same x' = u, its partial by u NaN.
class NanPartials final : public Block {
 public:
  NanPartials() {
    declare_input("u");
    declare_state_output("y", 0, 1);
    declare_sample_time(SampleTime::continuous());
  }
  void configure(Configuration& config) override {
    config.set_continuous_state_size(1);
    config.set_supplies_jacobian();
  }
  void output(Context&) const override {}
  void derivatives(Context& c) const override { c.derivatives()[0] = c.input_value(0); }
  bool jacobian(const Context&, BlockJacobian& jacobian) const override {
    jacobian.derivative_by_input(0, 0, 0, std::nan(""));
    return true;
  }
};

}  // namespace

TEST_CASE("a block's partial by an input its output does not read is its run's failure",
          "[solver][jacobian]") {
  BlockRegistry registry = builtin_registry();
  add_test_block<BadPartials>(registry, "BadPartials");
  add_test_block<NanPartials>(registry, "NanPartials");
  // The message of a run of `type` fed back through a Gain under `solver`.
  const auto failure = [&](const std::string& type, const std::string& solver) {
    const std::string body = "<block type=\"" + type + R"(" name="b"/>
      <block type="Gain" name="k" gain="-1"/>
      <connect from="b" to="k"/><connect from="k" to="b"/>)";
    const std::string simulation = R"(<simulation stop="1" solver=")" + solver + "\"/>";
    return std::string(
        run_failure(compile(load_diagram_text(diagram(body, simulation), "test.xml"), registry))
            .what());
  };
  CHECK_THAT(failure("BadPartials", "cvode"),
             Catch::Contains("block 'b' (BadPartials, built-in) failed at t = ") &&
                 Catch::Contains("its jacobian() gave an entry of output 'y' by input "
                                 "'u', which it does not depend on"));
  CHECK_THAT(failure("NanPartials", "rosenbrock23"),
             Catch::Contains("block 'b' (NanPartials, built-in) failed at t = 0: its jacobian() "
                             "gave a partial derivative of the derivative of state 0 by input "
                             "'u' that is not finite (NaN)"));
}

TEST_CASE("the expression blocks' partials: exact, and none where one is not finite",
          "[solver][jacobian]") {
  const auto ode = make_builtin_block(
      "ODE", {{"states", "2"},
              {"derivatives", "sqrt(x1) + atan2(x2, x1); x1 > 1 ? -x2^3 : min(x1, 2*x2)"}});
  BlockHarness h(*ode, {});
  h.continuous_state = {4, 0.5};
  BlockJacobian j;
  REQUIRE(h.jacobian(j));
  std::map<std::pair<int, int>, double> d;
  for (const BlockJacobian::Entry& e : j.entries()) d[{e.of_element, e.by_element}] += e.value;
  const double r2 = 4 * 4 + 0.5 * 0.5;
  CHECK(d[{0, 0}] == Approx(0.25 - 0.5 / r2).epsilon(1e-15));
  CHECK(d[{0, 1}] == Approx(4 / r2).epsilon(1e-15));
  CHECK(d[{1, 0}] == 0);
  CHECK(d[{1, 1}] == Approx(-3 * 0.25).epsilon(1e-15));
  h.continuous_state = {0, 1};  // sqrt's slope at 0
  j.clear();
  CHECK_FALSE(h.jacobian(j));
}

TEST_CASE("cvode and rosenbrock23 on the giving blocks agree with dopri5", "[solver][jacobian]") {
  for (const char* solver : {"cvode", "rosenbrock23"}) {
    INFO(solver);
    const std::string simulation = std::string(R"(<simulation stop="2" solver=")") + solver +
                                   R"(" rtol="1e-9" atol="1e-12"/>)";
    const std::string reference =
        R"(<simulation stop="2" solver="dopri5" rtol="1e-12" atol="1e-14"/>)";
    const std::string log = R"(<log signal="i" every="0.5"/><log signal="p" every="0.5"/>)";
    const Table t = run(compile_text(diagram(std::string(kEveryGivingBlock) + log, simulation)));
    const Table r = run(compile_text(diagram(std::string(kEveryGivingBlock) + log, reference)));
    REQUIRE(t.rows.size() == r.rows.size());
    for (const char* column : {"i[0]", "i[1]", "p[0]", "p[1]"}) {
      CHECK(max_difference(t.column(column), r.column(column)) < 1e-6);
    }
  }
}

TEST_CASE("the expression blocks' partials: every operation muParser has, as its values",
          "[solver][jacobian]") {
  // Each reads u1 = 0.7 and u2 = 0.3, against central differences of the Fcn's own output.
  for (const char* expression : {"u1 + u2",
                                 "u1 - u2",
                                 "u1 * u2",
                                 "u1 / u2",
                                 "u1 ^ u2",
                                 "u1 ^ 3",
                                 "-u1 ^ 2",
                                 "2 ^ 3 ^ u2",
                                 "u1 ^ -u2",
                                 "2 * -u2",
                                 "1 - -u1",
                                 "sin(u1) * cos(u2)",
                                 "tan(u1) + asin(u2) + acos(u2)",
                                 "atan(u1) + sinh(u2) + cosh(u1) + tanh(u2)",
                                 "asinh(u1) + acosh(1 + u2) + atanh(u2)",
                                 "log(u1) + ln(u2) + log2(u1) + log10(u2)",
                                 "exp(u1 * u2) + sqrt(u1)",
                                 "abs(u1 - u2) + sign(u1) + rint(u2)",
                                 "min(u1, u2, 1) + max(u1, 2 * u2)",
                                 "sum(u1, u2, u1 * u2) + avg(u1, u2)",
                                 "atan2(u2, u1)",
                                 "u1 > u2 ? u1 * u1 : u2",
                                 "u1 < u2 || u2 >= 0.2 ? u2 ^ 2 : 0",
                                 "(u1 <= 0.8 && u2 != 0) * u1 + (u1 == u2) * u2",
                                 "_pi * u1 + _e * u2 + pi",
                                 "1.5e-1 * u1 + .5 * u2 + 2. * u1"}) {
    INFO(expression);
    const auto f = make_builtin_block("Fcn", {{"expression", expression}, {"inputs", "1"}});
    BlockHarness h(*f, {2});
    const std::vector<double> u{0.7, 0.3};
    h.set_input(0, u);
    BlockJacobian j;
    REQUIRE(h.jacobian(j));
    std::vector<double> given(2, 0.0);
    for (const BlockJacobian::Entry& e : j.entries())
      given[static_cast<std::size_t>(e.by_element)] += e.value;
    for (std::size_t k = 0; k < 2; ++k) {
      const double step = 1e-6;
      std::vector<double> at = u;
      at[k] = u[k] + step;
      h.set_input(0, at);
      h.output();
      const double above = h.value(0);
      at[k] = u[k] - step;
      h.set_input(0, at);
      h.output();
      const double below = h.value(0);
      h.set_input(0, u);
      CHECK(given[k] == Approx((above - below) / (2 * step)).epsilon(1e-7).margin(1e-8));
    }
  }
}

TEST_CASE("the expression blocks' partials where terms cancel", "[solver][jacobian]") {
  // u^3 - 3.375 near its root: muParser computes u^3 as u*u*u, the reading as pow(u, 3); the
  // two differ in the last bit of terms of 3.375, which their difference must not refuse.
  const auto f = make_builtin_block("Fcn", {{"expression", "u1^3 - 3.375"}, {"inputs", "1"}});
  BlockHarness h(*f, {1});
  for (int k = -100; k <= 100; ++k) {
    const double u = 1.5 + k * 1e-9;
    h.set_input(0, {u});
    BlockJacobian j;
    INFO("u = " << u);
    REQUIRE(h.jacobian(j));
    CHECK(j.entries().at(0).value == Approx(3 * u * u).epsilon(1e-12));
  }
}

TEST_CASE("a block no derivative reads leaves the Jacobian to the blocks' partials",
          "[solver][jacobian]") {
  // x' = -x; the Saturation (no partials) reads x but feeds only a log.
  const CompiledModel model = compile_text(diagram(R"(
    <block type="Integrator" name="x" initial="1"/><block type="Gain" name="k" gain="-1"/>
    <connect from="x" to="k"/><connect from="k" to="x"/>
    <block type="Saturation" name="sat" lower="0" upper="0.5"/>
    <connect from="x" to="sat"/><log signal="sat"/>)"));
  CHECK(analytic_columns(model) == std::vector<int>{0});
}

TEST_CASE("an expression nested too deep for the second reading gives no partials",
          "[solver][jacobian]") {
  // muParser takes a tower of 300 powers; the reading for derivatives, a recursive descent,
  // stops at 200 levels instead of exhausting the stack (a hostile diagram's text).
  std::string tower;
  for (int i = 0; i < 300; ++i) tower += "u1^";
  const auto f = make_builtin_block("Fcn", {{"expression", tower + "1"}, {"inputs", "1"}});
  BlockHarness h(*f, {1});
  h.set_input(0, {1.0});
  BlockJacobian j;
  CHECK_FALSE(h.jacobian(j));
  h.output();
  CHECK(h.value(0) == 1);  // muParser still evaluates it
}
