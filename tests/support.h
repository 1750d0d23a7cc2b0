// Helpers shared by the tests: compile and run diagrams written inline.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "blockflow/compiler.h"
#include "blockflow/registry.h"
#include "blockflow/simulator.h"

namespace blockflow::testing {

// A diagram file shipped with blockflow, by its path from the source tree's top.
std::string source_path(const std::string& relative);

CompiledModel compile_text(const std::string& xml, const CompileOptions& options = {});
CompiledModel compile_file(const std::string& path, const CompileOptions& options = {});

// The full text of the DiagramError `compile` throws, or "" if it throws none.
std::string diagram_error(const std::function<void()>& compile);
// That of compiling `xml` (file name "test.xml").
std::string compile_error(const std::string& xml, const CompileOptions& options = {});

struct Table {
  std::string csv;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;  // empty cells are NaN
  RunSummary summary;
  int parts = 1;  // the model's, for a fixed-step explicit solver (Simulation::stage_parts)

  std::vector<double> column(const std::string& name) const;
  std::vector<double> times() const { return column("time"); }
};

Table run(const CompiledModel& model, const SimulationOptions& options = {});
// The CSV a run writes and how it ends: "" or the SimulationError's text.
struct Outcome {
  std::string csv;
  std::string error;
  int parts = 1;
};
// `stop`: request a stop at the run's first progress report (after 4 096 major steps).
Outcome run_outcome(const CompiledModel& model, const SimulationOptions& options,
                    bool stop = false);
// The SimulationError running `model` (logging nothing) stops with; throws
// std::logic_error if the run ends normally, which fails the test that asked.
SimulationError run_failure(const CompiledModel& model);
Table run_text(const std::string& xml, const CompileOptions& options = {});

// A built-in block of `type` as the compiler builds one: the parameters `written` as in a
// diagram (expressions, lists, brackets), the rest at their defaults. Fails the test when
// there is no such type; a bad parameter throws DiagramError as compile() would.
std::unique_ptr<Block> make_builtin_block(const std::string& type,
                                          const std::map<std::string, std::string>& written = {});
// The compiled block named `name`; std::logic_error when there is none.
const CompiledBlock& block_named(const CompiledModel& model, const std::string& name);
// The largest |a[i] - b[i]|; the lengths must agree.
double max_difference(const std::vector<double>& a, const std::vector<double>& b);
// A ball dropped at rest from h0 under gravity g, bouncing with restitution e: its first
// `count` bounce times, the first at sqrt(2 h0 / g), each next one 2 e^k v1 / g later,
// v1 = sqrt(2 g h0).
std::vector<double> bounce_times(double h0, double g, double e, int count);

// `<diagram>` around `body`, with a simulation element.
std::string diagram(const std::string& body,
                    const std::string& simulation = R"(<simulation stop="1" step="0.01"/>)");

// Registers a test block type without parameters: BLOCK is default-constructed.
template <typename BlockClass>
void add_test_block(BlockRegistry& registry, const char* type) {
  registry.add({type, "a test block", {}, {}, {}, [](const ParameterValues&) {
                  return std::make_unique<BlockClass>();
                }});
}

// One block outside any diagram, with inputs set by hand: for block-level tests.
class BlockHarness {
 public:
  BlockHarness(Block& block, const std::vector<int>& input_widths);

  void set_input(int port, const std::vector<double>& values);
  double value(int output_port, int element = 0) const;  // an output's value

  void initialize(double t = 0);
  void output(double t = 0) { call(&Block::output, t); }
  void update(double t = 0) { call(&Block::update, t); }
  void derivatives(double t = 0) { call(&Block::derivatives, t); }
  bool jacobian(BlockJacobian& jacobian, double t = 0);

  std::vector<double> signals, continuous_state, derivative, discrete_state, modes, scratch;

 private:
  void call(void (Block::*method)(Context&) const, double t);
  // The block's Context at t, for `evaluation` and `ports` to outlive.
  Context context(std::vector<SignalSlice>& ports, detail::Evaluation& evaluation, double t);
  Block& block_;
  std::vector<SignalSlice> inputs_, outputs_;
};

}  // namespace blockflow::testing
