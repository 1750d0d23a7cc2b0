// A run in steps (Simulation::start, advance_to, refresh_outputs, finish): what an FMU's
// doStep drives. It must give the whole run's numbers, and treat a change from outside
// the model as an event.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "blockflow/diagram.h"
#include "blockflow/error.h"
#include "blockflow/log_sink.h"
#include "fmi/export/exported_ports.h"
#include "library.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;

namespace {

// The whole run's rows, and a run in `pieces` advances of (stop - start) / pieces each,
// then to the end.
struct Rows {
  SignalTable table;
  RunSummary summary;
};

Rows whole_run(const CompiledModel& model) {
  Rows rows;
  Simulation simulation(model);
  rows.summary = simulation.run(&rows.table);
  return rows;
}

Rows run_in_steps(const CompiledModel& model, int pieces) {
  Rows rows;
  Simulation simulation(model);
  simulation.start(&rows.table);
  const double span = model.stop_time - model.start_time;
  for (int k = 1; k <= pieces; ++k) {
    const double t = model.start_time + span * k / pieces;
    REQUIRE(simulation.advance_to(t, &rows.table));
    CHECK(simulation.time() == t);
  }
  CHECK_FALSE(simulation.advance_to(std::numeric_limits<double>::infinity(), &rows.table));
  rows.summary = simulation.finish();
  return rows;
}

// A value set from outside the model, and where a signal's value is shown outside: an
// exported FMU's inputs and outputs (fmi::ExportedInput, fmi::ExportedOutput).
struct Outside {
  double input = 1;
  double shown = std::nan("");
  BlockRegistry registry = builtin_registry();
  Outside() {
    registry.add({"OutsideValue", "test", {}, {}, {}, [this](const ParameterValues&) {
                    return std::make_unique<fmi::ExportedInput>(&input);
                  }});
    registry.add({"ShownValue", "test", {}, {}, {}, [this](const ParameterValues&) {
                    return std::make_unique<fmi::ExportedOutput>(&shown);
                  }});
  }
  // outside -> gain (3) -> shown, and outside -> integrator -> x (logged).
  CompiledModel model(const std::string& solver) {
    return compile(load_diagram_text(
                       diagram(R"(
      <block type="OutsideValue" name="u"/>
      <block type="Gain" name="k" gain="3"/>
      <block type="ShownValue" name="y"/>
      <block type="Integrator" name="x"/>
      <connect from="u" to="k"/>
      <connect from="k" to="y"/>
      <connect from="u" to="x"/>
      <log signal="x"/>)",
                               R"(<simulation stop="2" step="0.01" solver=")" + solver + R"("/>)"),
                       "test.xml"),
                   registry);
  }
};

}  // namespace

TEST_CASE("A fixed-step run in steps gives the whole run's rows, bit for bit", "[stepped]") {
  CompileOptions options;
  options.stop = "0.5";
  const CompiledModel model = compile_file(source_path("diagrams/pid_lugre.xml"), options);
  const Rows whole = whole_run(model);
  const Rows stepped = run_in_steps(model, 50);
  REQUIRE(stepped.table.rows() == whole.table.rows());
  REQUIRE(stepped.table.names() == whole.table.names());
  for (std::size_t r = 0; r < whole.table.rows(); ++r) {
    REQUIRE(stepped.table.times()[r] == whole.table.times()[r]);
    for (int c = 0; c < static_cast<int>(whole.table.names().size()); ++c) {
      const double a = whole.table.at(r, c), b = stepped.table.at(r, c);
      REQUIRE((a == b || (std::isnan(a) && std::isnan(b))));
    }
  }
  CHECK(stepped.summary.major_steps == whole.summary.major_steps);
  CHECK(stepped.summary.end_time == whole.summary.end_time);
}

TEST_CASE("An error-controlled run in steps ends where the whole run does, within its tolerance",
          "[stepped]") {
  const CompiledModel model = compile_text(diagram(R"(
      <block type="Integrator" name="x" initial="1"/>
      <block type="Gain" name="minus" gain="-1"/>
      <connect from="x" to="minus"/>
      <connect from="minus" to="x"/>
      <log signal="x"/>)",
                                                   R"(<simulation stop="3" solver="dopri5"
                                                      rtol="1e-10" atol="1e-12"/>)"));
  const Rows stepped = run_in_steps(model, 30);
  const Rows whole = whole_run(model);
  const SignalTable& t = stepped.table;
  // The pauses end steps early, so not the same steps: the same end within the tolerance.
  CHECK(whole.table.times().back() == 3);
  CHECK(t.at(t.rows() - 1, t.find("x")) ==
        Approx(whole.table.at(whole.table.rows() - 1, whole.table.find("x"))).epsilon(1e-9));
  // A row at the start of each piece (its major step) and one at the end.
  REQUIRE(t.rows() >= 31);
  CHECK(t.times().back() == 3);
  CHECK(t.at(t.rows() - 1, t.find("x")) == Approx(std::exp(-3.0)).epsilon(1e-9));
  for (std::size_t r = 0; r < t.rows(); ++r) {
    CHECK(t.at(r, t.find("x")) == Approx(std::exp(-t.times()[r])).epsilon(1e-9));
  }
}

TEST_CASE("A value changed from outside is an input step: shown at once, integrated exactly",
          "[stepped]") {
  for (const char* solver : {"rk4", "dopri5", "bs23", "rosenbrock23", "cvode", "ida"}) {
    INFO(solver);
    Outside outside;
    const CompiledModel model = outside.model(solver);
    Simulation simulation(model);
    SignalTable table;
    outside.input = 1;
    simulation.start(&table);
    CHECK(outside.shown == 3);  // the outputs at the start, before its major step
    REQUIRE(simulation.advance_to(1, &table));
    CHECK(outside.shown == 3);
    outside.input = 2;
    simulation.refresh_outputs();
    CHECK(outside.shown == 6);  // a direct path shows the new value at the same instant
    REQUIRE_FALSE(simulation.advance_to(5, &table));  // the run ends at its stop time, 2
    CHECK(simulation.time() == 2);
    simulation.finish();
    // x = t on [0, 1], then 1 + 2 (t - 1): the solver restarted at the step, not carrying
    // the slope from before it (FSAL, multistep history).
    const int x = table.find("x");
    CHECK(table.at(table.rows() - 1, x) == Approx(3).epsilon(1e-9));
    for (std::size_t r = 0; r < table.rows(); ++r) {
      const double t = table.times()[r];
      CHECK(table.at(r, x) == Approx(t <= 1 ? t : 1 + 2 * (t - 1)).epsilon(1e-9).margin(1e-12));
    }
  }
}

TEST_CASE("A run in steps: advancing to where it is does nothing, and errors name the block",
          "[stepped]") {
  Outside outside;
  const CompiledModel model = outside.model("rk4");
  Simulation simulation(model);
  CHECK_THROWS_AS(simulation.advance_to(1), std::logic_error);  // not started
  simulation.start();
  REQUIRE(simulation.advance_to(0.5));
  REQUIRE(simulation.advance_to(0.5));
  CHECK(simulation.time() == 0.5);
  outside.input = std::nan("");
  CHECK_THROWS_WITH(simulation.refresh_outputs(),
                    Catch::Contains("output 'y' of block 'u' (OutsideValue) is NaN at t = 0.5"));
}
