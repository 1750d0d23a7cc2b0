// The Jacobian's sparsity taken from a diagram (core/src/jacobian_sparsity.h), its grouping
// of columns, and cvode's Jacobian by groups on a long chain of lags against its closed form.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "jacobian_sparsity.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// Column j's rows, as a set.
std::set<int> column(const JacobianSparsity& s, int j) {
  return {s.rows.begin() + s.column_starts[static_cast<std::size_t>(j)],
          s.rows.begin() + s.column_starts[static_cast<std::size_t>(j) + 1]};
}

int state_of(const CompiledModel& model, const std::string& block) {
  return block_named(model, block).continuous_offset;
}

// No two columns of a group have a row in common, and every column is in one group.
void check_groups(const JacobianSparsity& s, const std::vector<std::vector<int>>& groups) {
  std::vector<int> seen(static_cast<std::size_t>(s.size), 0);
  for (const std::vector<int>& group : groups) {
    std::set<int> rows;
    for (int j : group) {
      ++seen[static_cast<std::size_t>(j)];
      for (int i : column(s, j)) CHECK(rows.insert(i).second);
    }
  }
  for (int count : seen) CHECK(count == 1);
}

// A unit step through a lag of 1e-6 s (the stiff one), then `lags` lags of 1 s.
std::string chain_of_lags(int lags) {
  std::string body = R"(<block type="Step" name="u" time="0"/>
    <block type="TransferFunction" name="stiff" denominator="1e-6, 1"/>
    <connect from="u" to="stiff"/>)";
  std::string previous = "stiff";
  for (int i = 1; i <= lags; ++i) {
    const std::string name = "lag" + std::to_string(i);
    body += R"(<block type="TransferFunction" name=")" + name + R"("/><connect from=")" + previous +
            R"(" to=")" + name + R"("/>)";
    previous = name;
  }
  return body + R"(<log signal=")" + previous + R"(" name="y"/>)";
}

// The regularized lower incomplete gamma function P(a, x), by its series (x not far past a):
// the step response of a lags of 1 s in a row.
double gamma_p(double a, double x) {
  if (x <= 0) return 0;
  double term = 1, sum = 1;
  for (int k = 1; term > 1e-17 * sum; ++k) {
    term *= x / (a + k);
    sum += term;
  }
  return std::exp(a * std::log(x) - x - std::lgamma(a + 1)) * sum;
}

}  // namespace

TEST_CASE("the Jacobian's sparsity follows direct feedthrough from state to derivative",
          "[solver][cvode][sparsity]") {
  // a -> gain -> b: b's derivative reads a's state through the gain. A sample-and-hold
  // between b and c holds inside a step: c reads only itself. d is in an algebraic loop
  // (sum = d + k sum) fed back to nothing but itself, and reads b through it.
  const CompiledModel model = compile_text(diagram(R"(
    <block type="Integrator" name="a" initial="1"/>
    <block type="Gain" name="gain" gain="2"/>
    <block type="TransferFunction" name="b" denominator="1, 1"/>
    <block type="ZeroOrderHold" name="hold" sample_time="0.1"/>
    <block type="TransferFunction" name="c" denominator="1, 1"/>
    <block type="Sum" name="sum" signs="+++"/>
    <block type="Gain" name="k" gain="0.5"/>
    <block type="Integrator" name="d"/>
    <connect from="a" to="gain"/><connect from="gain" to="b"/>
    <connect from="b" to="hold"/><connect from="hold" to="c"/>
    <connect from="b" to="sum.1"/><connect from="d" to="sum.2"/>
    <connect from="sum" to="k"/><connect from="k" to="sum.3"/>
    <connect from="sum" to="d"/>
    <connect from="c" to="a"/>)"));
  const JacobianSparsity s = detail::derivative_sparsity(model);
  REQUIRE(s.size == 4);
  const int a = state_of(model, "a"), b = state_of(model, "b"), c = state_of(model, "c"),
            d = state_of(model, "d");
  // Each block's derivatives are taken to read all its states (the Integrator's do not).
  CHECK(column(s, a) == std::set<int>{a, b});
  CHECK(column(s, b) == std::set<int>{b, d});  // through the loop's sum to d
  CHECK(column(s, c) == std::set<int>{a, c});
  CHECK(column(s, d) == std::set<int>{d});
  check_groups(s, detail::independent_columns(s));
}

TEST_CASE("a vector state output adds each state it carries", "[solver][cvode][sparsity]") {
  // y is the ODE's state (x1, x2) read element by element by two lags: each lag reads both,
  // its port's whole width, and each of the ODE's derivatives reads both of its states.
  const CompiledModel model = compile_text(diagram(R"(
    <block type="ODE" name="p" states="2" initial="1, 0" derivatives="x2; -x1"/>
    <block type="Demux" name="split" outputs="2"/>
    <block type="TransferFunction" name="l1"/><block type="TransferFunction" name="l2"/>
    <connect from="p" to="split"/>
    <connect from="split.1" to="l1"/><connect from="split.2" to="l2"/>)"));
  const JacobianSparsity s = detail::derivative_sparsity(model);
  const int p = state_of(model, "p"), l1 = state_of(model, "l1"), l2 = state_of(model, "l2");
  CHECK(column(s, p) == std::set<int>{p, p + 1, l1, l2});
  CHECK(column(s, l1) == std::set<int>{l1});
  CHECK(column(s, l2) == std::set<int>{l2});
}

TEST_CASE("independent columns: a chain in two groups, any pattern in valid ones",
          "[solver][cvode][sparsity]") {
  const CompiledModel chain = compile_text(diagram(chain_of_lags(30)));
  const JacobianSparsity s = detail::derivative_sparsity(chain);
  CHECK(s.rows.size() == 2 * 31 - 1);  // bidiagonal
  CHECK(detail::independent_columns(s).size() == 2);
  std::mt19937 random(7);
  for (int trial = 0; trial < 50; ++trial) {
    JacobianSparsity r;
    r.size = 1 + static_cast<int>(random() % 40);
    r.column_starts.push_back(0);
    for (int j = 0; j < r.size; ++j) {
      for (int i = 0; i < r.size; ++i) {
        if (random() % 5 == 0 || i == j) r.rows.push_back(i);
      }
      r.column_starts.push_back(static_cast<int>(r.rows.size()));
    }
    check_groups(r, detail::independent_columns(r));
  }
}

namespace {

// The chain of 300 lags with a stiff one under `solver` against its closed form: the lags'
// step response is P(300, t); the stiff lag's 1e-6 s delays it by 1e-6 s (2e-8 at most).
SolverStats chain_against_closed_form(const std::string& solver) {
  const Table t =
      run_text(diagram(chain_of_lags(300), R"(<simulation stop="500" solver=")" + solver +
                                               R"(" rtol="1e-8" atol="1e-12"/>)"));
  const std::vector<double> time = t.times(), y = t.column("y");
  double worst = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    worst = std::max(worst, std::abs(y[i] - gamma_p(300, time[i])));
  }
  CHECK(worst < 1e-6);  // measured 2.2e-7 under cvode
  const SolverStats& stats = t.summary.solver;
  INFO(stats.evaluations << " evaluations, " << stats.accepted << " steps, " << stats.jacobians
                         << " Jacobians");
  CHECK(stats.jacobians > 0);
  return stats;
}

}  // namespace

TEST_CASE(
    "cvode on a chain of 300 lags with a stiff one: its closed form, at 2 evaluations "
    "a Jacobian",
    "[solver][cvode][sparsity]") {
  // 301 states: KLU's sparse LU, the Jacobian from the lags' own partials.
  const SolverStats stats = chain_against_closed_form("cvode");
  // Each step takes one evaluation or a few (Newton's iterations); each Jacobian two.
  CHECK(stats.evaluations < 2 * (stats.accepted + stats.rejected) + 2 * stats.jacobians);
}

TEST_CASE("a DAE's residual sparsity: the states' rows with x', the constraints' from their inputs",
          "[solver][ida][sparsity]") {
  // y = (h1, h2, l, q): the two tanks of examples/models/two_tanks.xml beside a lag l that
  // reads nothing of them.
  const CompiledModel model = compile_text(diagram(R"xml(
    <block type="Integrator" name="h1" initial="2"/><block type="Integrator" name="h2" initial="1"/>
    <block type="Gain" name="out" gain="-1"/><block type="Gain" name="in" gain="1"/>
    <block type="AlgebraicConstraint" name="q" initial_guess="0.1"/>
    <block type="Fcn" name="loss" inputs="3" expression="u1 - u2 - 100*u3*abs(u3)"/>
    <block type="Step" name="u"/><block type="TransferFunction" name="l"/>
    <connect from="q" to="out"/><connect from="q" to="in"/>
    <connect from="out" to="h1"/><connect from="in" to="h2"/>
    <connect from="h1" to="loss.u1"/><connect from="h2" to="loss.u2"/>
    <connect from="q" to="loss.u3"/><connect from="loss" to="q"/>
    <connect from="u" to="l"/>)xml"));
  REQUIRE(model.continuous_state_size == 3);
  REQUIRE(model.algebraic_size == 1);
  const JacobianSparsity s = detail::residual_sparsity(model);
  REQUIRE(s.size == 4);
  const int h1 = state_of(model, "h1"), h2 = state_of(model, "h2"), l = state_of(model, "l");
  const int q = 3;
  CHECK(column(s, h1) == std::set<int>{h1, q});  // x' of h1, and the loss
  CHECK(column(s, h2) == std::set<int>{h2, q});
  CHECK(column(s, l) == std::set<int>{l});
  CHECK(column(s, q) == std::set<int>{h1, h2, q});  // both tanks' flows, and the loss
  check_groups(s, detail::independent_columns(s));
}

TEST_CASE("ida on a chain of 300 lags with a stiff one: its closed form, by groups of columns",
          "[solver][ida][sparsity]") {
  const SolverStats stats = chain_against_closed_form("ida");
  // A Jacobian in 2 groups (the bidiagonal chain), not 301 columns.
  CHECK(stats.evaluations < 3 * (stats.accepted + stats.rejected) + 2 * stats.jacobians);
}
