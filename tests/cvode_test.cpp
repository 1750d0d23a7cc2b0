// The cvode solvers (SUNDIALS' CVODE, docs/solvers.md): against closed forms, against
// rosenbrock23 on a stiff chemical system, with zero crossings, and their faults.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "blockflow/diagram.h"
#include "library.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

std::string simulation(const std::string& solver, const std::string& stop,
                       const std::string& extra = "") {
  return R"(<simulation stop=")" + stop + R"(" solver=")" + solver + R"(" )" + extra + "/>";
}

double max_error_against(const Table& t, const std::string& column, double (*exact)(double)) {
  const std::vector<double> time = t.times(), x = t.column(column);
  double worst = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    worst = std::max(worst, std::abs(x[i] - exact(time[i])));
  }
  return worst;
}

// x' = -1000 (x - cos t) - sin t, x(0) = 1: x = cos t, a slow solution beside a fast mode
// (time constant 1 ms) that an explicit method must resolve to stay stable.
const std::string kStiff = R"xml(
  <block type="ODE" name="p" states="1" initial="1" derivatives="-1000*(x1 - cos(t)) - sin(t)"/>
  <log signal="p" name="x"/>)xml";

// Robertson's chemical kinetics (Hairer & Wanner, Solving ODEs II, ROBER).
const std::string kRobertson = R"xml(
  <block type="ODE" name="r" states="3" initial="1, 0, 0"
         derivatives="-0.04*x1 + 1e4*x2*x3; 0.04*x1 - 1e4*x2*x3 - 3e7*x2^2; 3e7*x2^2"/>
  <log signal="r" name="y"/>)xml";

// Passes its input on until t = 0.5, then throws at every evaluation.
class ThrowsFromHalf final : public Block {
 public:
  ThrowsFromHalf() {
    declare_input("u", 1);
    declare_output("y", 1);
  }
  void output(Context& context) const override {
    if (context.time() >= 0.5) throw std::runtime_error("gave up");
    context.output(0)[0] = context.input(0)[0];
  }
};

}  // namespace

TEST_CASE("a block that throws inside a cvode or ida step is reported at the time it threw",
          "[solver][cvode]") {
  // Adams' fixed-point iteration would take the failure for one it can recover from by a
  // smaller step: the time must stay that of the throw.
  for (const char* solver : {"cvode", "cvode_adams", "ida"}) {
    INFO(solver);
    BlockRegistry registry = builtin_registry();
    add_test_block<ThrowsFromHalf>(registry, "ThrowsFromHalf");
    const CompiledModel model =
        compile(load_diagram_text(diagram(R"(<block type="Constant" name="one" value="1"/>
          <block type="Integrator" name="x"/><connect from="one" to="x"/>
          <block type="ThrowsFromHalf" name="late"/><block type="Integrator" name="z"/>
          <connect from="x" to="late"/><connect from="late" to="z"/><log signal="z"/>)",
                                          simulation(solver, "1")),
                                  "test.xml"),
                registry);
    const Outcome o = run_outcome(model, SimulationOptions{0});
    const std::string marker = "threw at t = ";
    const std::size_t at = o.error.find(marker);
    REQUIRE(at != std::string::npos);
    const double t = std::stod(o.error.substr(at + marker.size()));
    CHECK(t >= 0.5);
    CHECK(t <= 1);
    CHECK_THAT(o.error, Catch::EndsWith("gave up"));
  }
}

TEST_CASE("cvode follows a stiff system's closed form in far fewer steps than dopri5",
          "[solver][cvode]") {
  const std::string tolerances = R"(rtol="1e-8" atol="1e-10")";
  const Table bdf = run_text(diagram(kStiff, simulation("cvode", "10", tolerances)));
  const Table explicit_rk = run_text(diagram(kStiff, simulation("dopri5", "10", tolerances)));
  CHECK(max_error_against(bdf, "x", [](double t) { return std::cos(t); }) < 1e-6);
  // dopri5's steps are held by stability near the fast mode's 1 ms, cvode's by accuracy.
  CHECK(bdf.summary.solver.accepted * 3 < explicit_rk.summary.solver.accepted);
  CHECK(bdf.summary.solver.jacobians > 0);
}

TEST_CASE("cvode_adams follows a harmonic oscillator's closed form", "[solver][cvode]") {
  const Table t =
      run_text(diagram(R"(
    <block type="ODE" name="o" states="2" initial="1, 0" derivatives="x2; -x1"/>
    <log signal="o" name="x"/>)",
                       simulation("cvode_adams", "10", R"(rtol="1e-10" atol="1e-12")")));
  CHECK(max_error_against(t, "x[0]", [](double s) { return std::cos(s); }) < 1e-7);
  CHECK(max_error_against(t, "x[1]", [](double s) { return -std::sin(s); }) < 1e-7);
}

TEST_CASE("cvode and rosenbrock23 agree on Robertson's kinetics, and its mass is kept",
          "[solver][cvode]") {
  // The reference: rosenbrock23, an independent method, at a tolerance 100 times tighter.
  const Table reference = run_text(
      diagram(kRobertson, simulation("rosenbrock23", "40", R"(rtol="1e-10" atol="1e-14")")));
  const Table t =
      run_text(diagram(kRobertson, simulation("cvode", "40", R"(rtol="1e-8" atol="1e-14")")));
  const double y1 = t.column("y[0]").back(), y2 = t.column("y[1]").back(),
               y3 = t.column("y[2]").back();
  CHECK(std::abs(y1 / reference.column("y[0]").back() - 1) < 1e-6);
  CHECK(std::abs(y2 / reference.column("y[1]").back() - 1) < 1e-5);
  CHECK(std::abs(y3 / reference.column("y[2]").back() - 1) < 1e-6);
  CHECK(std::abs(y1 + y2 + y3 - 1) < 1e-10);
  CHECK(y1 == Approx(0.7158).epsilon(1e-3));  // Hairer & Wanner's figure at t = 40
}

TEST_CASE("cvode locates the bouncing ball's impacts", "[solver][cvode][events]") {
  // h'' = -9.81 from 10 m, v <- -0.8 v at each impact: t1 = sqrt(2 h0/g), then flights of
  // 2 e^n v1/g.
  const Table t = run_text(diagram(R"(<block type="Constant" name="gravity" value="-9.81"/>
    <block type="Integrator" name="v" reset="falling" initial_source="external" state_port="on"/>
    <block type="Integrator" name="h" initial="10"/>
    <block type="Gain" name="bounce" gain="-0.8"/>
    <connect from="gravity" to="v.u"/><connect from="v.y" to="h.u"/>
    <connect from="h" to="v.reset"/><connect from="v.state" to="bounce"/>
    <connect from="bounce" to="v.x0"/><log signal="h" name="h"/>)",
                                   simulation("cvode", "8", R"(rtol="1e-10" atol="1e-12")")));
  const double g = 9.81, t1 = std::sqrt(2 * 10 / g), v1 = g * t1;
  std::vector<double> expected{t1};
  while (expected.size() < 4) {
    const double n = static_cast<double>(expected.size());
    expected.push_back(expected.back() + 2 * std::pow(0.8, n) * v1 / g);
  }
  std::vector<double> impacts;
  const std::vector<double> time = t.times();
  for (std::size_t i = 1; i < time.size(); ++i) {
    if (time[i] == time[i - 1]) impacts.push_back(time[i]);  // the event's two rows
  }
  REQUIRE(impacts.size() >= 4);
  for (std::size_t k = 0; k < 4; ++k) CHECK(std::abs(impacts[k] - expected[k]) < 1e-7);
}

TEST_CASE("cvode steps land on sample hits, and a discrete controller sees its plant",
          "[solver][cvode][rates]") {
  // A lag x' = u - x sampled every 0.1 s by a ZeroOrderHold: every hit is a major step.
  const Table t = run_text(diagram(R"(<block type="Constant" name="u" value="1"/>
    <block type="Sum" name="e" signs="+-"/><block type="Integrator" name="x"/>
    <connect from="u" to="e.1"/><connect from="x" to="e.2"/><connect from="e" to="x"/>
    <block type="ZeroOrderHold" name="s" sample_time="0.1"/><connect from="x" to="s"/>
    <log signal="s" name="s" every="0.1"/><log signal="x" name="x"/>)",
                                   simulation("cvode", "2", R"(rtol="1e-9" atol="1e-12")")));
  const std::vector<double> time = t.times(), s = t.column("s");
  int hits = 0;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (std::isnan(s[i])) continue;
    ++hits;
    CHECK(std::abs(time[i] / 0.1 - std::round(time[i] / 0.1)) < 1e-9);
    CHECK(std::abs(s[i] - (1 - std::exp(-time[i]))) < 1e-7);
  }
  CHECK(hits == 21);
}

TEST_CASE("cvode's faults and settings are reported as the other solvers' are", "[solver][cvode]") {
  // A tolerance below what the arithmetic can give: a run failure, one line, at the model.
  const Outcome o = run_outcome(
      compile_text(diagram(kStiff, simulation("cvode", "1", R"(rtol="1e-30" atol="0")"))), {});
  CHECK_THAT(o.error, Catch::Contains("cvode failed: could not take a step from t = 0: rtol and "
                                      "atol ask for more accuracy than the arithmetic has"));
  CHECK(o.error.find('\n') == std::string::npos);
  CHECK_THAT(
      compile_error(diagram(kStiff, simulation("cvode", "1", R"(max_order="2.5")"))),
      Catch::Contains("max_order is a whole number from 1 to 12 (cvode and ida go to 5 at most)"));
  // Kept for the cvode solvers, and no fault under another: --solver may change the method.
  CHECK(compile_error(diagram(kStiff, simulation("dopri5", "1", R"(max_order="2")"))).empty());
  CHECK(run_text(diagram(kStiff, simulation("cvode", "1", R"(max_order="12")"))).rows.size() > 1);
  // A lower order takes more steps for the same tolerance.
  const Table order2 =
      run_text(diagram(kStiff, simulation("cvode", "10", R"(rtol="1e-8" max_order="2")")));
  const Table order5 = run_text(diagram(kStiff, simulation("cvode", "10", R"(rtol="1e-8")")));
  CHECK(order2.summary.solver.accepted > order5.summary.solver.accepted);
}

TEST_CASE("a state that blows up ends a cvode or ida run with a failure at its block, never a hang",
          "[solver][cvode]") {
  // x' = x^2 from 1 has its pole at t = 1: steps shrink to the engine's minimum (16 ulps of
  // t), where CVODE gives up; below it, Adams crept on at one instant, writing rows forever.
  for (const char* solver : {"cvode", "cvode_adams", "ida"}) {
    INFO(solver);
    const Outcome o = run_outcome(compile_text(diagram(R"(
      <block type="ODE" name="x" states="1" initial="1" derivatives="x1^2"/><log signal="x"/>)",
                                                       simulation(solver, "2"))),
                                  SimulationOptions{0});
    CHECK_THAT(o.error, Catch::StartsWith("test.xml:4: error: ") &&
                            Catch::Contains("the largest error estimate is in state 0 of block "
                                            "'x' (ODE)"));
    CHECK(std::count(o.csv.begin(), o.csv.end(), '\n') < 5000);
  }
}

namespace {

// The values of `t`'s row at each time (a time written twice, before and after an event:
// its last row).
std::map<double, std::vector<double>> rows_by_time(const Table& t) {
  std::map<double, std::vector<double>> rows;
  for (const std::vector<double>& row : t.rows) rows[row.front()] = row;
  return rows;
}

}  // namespace

TEST_CASE("every shipped diagram runs under cvode and ida as under dopri5", "[solver][cvode]") {
  // Both at rtol 1e-10 and atol 1e-12, each run's rows compared at the times both wrote (the
  // sample hits, the stop) and at their last rows (a Stop block's event, located by each to
  // its own accuracy), each column against max(1, its largest |value|). Local errors of 1e-10
  // add up over 10^4 steps, and the PID's derivative in the LuGre diagrams amplifies them:
  // 1e-6 is the bound (measured in rbf_pid_lugre's u: 4e-7 under cvode, 8e-7 under ida).
  const double tolerance = 1e-6;
  int diagrams = 0;
  for (const char* folder : {"diagrams", "diagrams/examples", "examples/models"}) {
    for (const auto& entry : std::filesystem::directory_iterator(source_path(folder))) {
      if (entry.path().extension() != ".xml") continue;
      const std::string file = entry.path().string();
      if (!load_diagram_file(file).inports.empty()) continue;  // a subsystem, run by others
      for (const char* solver : {"cvode", "ida"}) {
        DYNAMIC_SECTION(std::string(folder) + "/" + entry.path().filename().string() + " " +
                        solver) {
          CompileOptions options;
          options.rtol = "1e-10";
          options.atol = "1e-12";
          options.solver = "dopri5";
          const Table reference = run(compile_file(file, options));
          options.solver = solver;
          const Table measured = run(compile_file(file, options));
          REQUIRE(measured.header == reference.header);
          std::vector<double> scale(reference.header.size(), 1.0);
          for (const std::vector<double>& row : reference.rows) {
            for (std::size_t j = 1; j < row.size(); ++j) {
              if (std::isfinite(row[j])) scale[j] = std::max(scale[j], std::abs(row[j]));
            }
          }
          const auto worst_difference = [&](const std::vector<double>& a,
                                            const std::vector<double>& b) {
            double worst = 0;
            for (std::size_t j = 1; j < a.size(); ++j) {
              if (std::isnan(a[j]) != std::isnan(b[j])) return HUGE_VAL;
              if (std::isnan(a[j])) continue;  // a column neither has written yet
              worst = std::max(worst, std::abs(a[j] - b[j]) / scale[j]);
            }
            return worst;
          };
          const std::map<double, std::vector<double>> cvode_rows = rows_by_time(measured);
          double worst = worst_difference(reference.rows.back(), measured.rows.back());
          int common = 0;
          for (const auto& [time, row] : rows_by_time(reference)) {
            const auto other = cvode_rows.find(time);
            if (other == cvode_rows.end()) continue;
            ++common;
            worst = std::max(worst, worst_difference(row, other->second));
          }
          INFO(common << " common times; largest scaled difference " << worst);
          CHECK(common >= 1);
          CHECK(worst <= tolerance);
          ++diagrams;
        }
      }
    }
  }
  CHECK(diagrams > 0);
}
