#include "support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "blockflow/csv_writer.h"
#include "blockflow/detail/context_layout.h"
#include "blockflow/diagram.h"
#include "library.h"
#include "parameter_evaluation.h"

namespace blockflow::testing {

std::string source_path(const std::string& relative) {
  return std::string(BLOCKFLOW_SOURCE_DIR) + "/" + relative;
}

CompiledModel compile_text(const std::string& xml, const CompileOptions& options) {
  const BlockRegistry registry = builtin_registry();
  return compile(load_diagram_text(xml, "test.xml"), registry, options);
}

CompiledModel compile_file(const std::string& path, const CompileOptions& options) {
  const BlockRegistry registry = builtin_registry();
  return compile(load_diagram_file(path), registry, options);
}

std::string diagram_error(const std::function<void()>& compile) {
  try {
    compile();
  } catch (const DiagramError& e) {
    return e.what();
  }
  return "";
}

std::string compile_error(const std::string& xml, const CompileOptions& options) {
  return diagram_error([&] { compile_text(xml, options); });
}

std::vector<double> Table::column(const std::string& name) const {
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] != name) continue;
    std::vector<double> values;
    for (const auto& row : rows) values.push_back(row[c]);
    return values;
  }
  throw std::invalid_argument("no column " + name);
}

namespace {

// What `write` writes through a CsvWriter, as text.
std::string csv_text(const std::function<void(CsvWriter&)>& write) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&buffer, &size);
  {
    CsvWriter csv(memory);
    write(csv);
  }
  std::fclose(memory);
  std::string text(buffer, size);
  std::free(buffer);
  return text;
}

}  // namespace

Table run(const CompiledModel& model, const SimulationOptions& options) {
  Table table;
  table.csv = csv_text([&](CsvWriter& csv) {
    Simulation simulation(model, options);
    table.summary = simulation.run(&csv);
    table.parts = simulation.stage_parts();
  });

  std::istringstream lines(table.csv);
  std::string line;
  std::getline(lines, line);
  std::istringstream names(line);
  for (std::string name; std::getline(names, name, ',');) table.header.push_back(name);
  while (std::getline(lines, line)) {
    std::vector<double> row;
    std::size_t begin = 0;
    for (std::size_t i = 0; i <= line.size(); ++i) {
      if (i == line.size() || line[i] == ',') {
        const std::string cell = line.substr(begin, i - begin);
        // strtod, not stod: a subnormal value (1e-316) is a value, not an error.
        row.push_back(cell.empty() ? std::nan("") : std::strtod(cell.c_str(), nullptr));
        begin = i + 1;
      }
    }
    table.rows.push_back(row);
  }
  return table;
}

Outcome run_outcome(const CompiledModel& model, const SimulationOptions& options, bool stop) {
  Outcome outcome;
  outcome.csv = csv_text([&](CsvWriter& csv) {
    Simulation simulation(model, options);
    outcome.parts = simulation.stage_parts();
    Simulation::Progress progress;
    if (stop) progress = [&](double) { simulation.request_stop(); };
    try {
      simulation.run(&csv, progress);
    } catch (const SimulationError& e) {
      outcome.error = e.what();
    }
  });
  return outcome;
}

SimulationError run_failure(const CompiledModel& model) {
  Simulation simulation(model);
  try {
    simulation.run(nullptr);
  } catch (const SimulationError& e) {
    return e;
  }
  throw std::logic_error("the run did not fail");
}

Table run_text(const std::string& xml, const CompileOptions& options) {
  return run(compile_text(xml, options));
}

std::string diagram(const std::string& body, const std::string& simulation) {
  return "<diagram name=\"test\" format=\"1\">\n" + simulation + "\n" + body + "\n</diagram>\n";
}

BlockHarness::BlockHarness(Block& block, const std::vector<int>& input_widths) : block_(block) {
  std::vector<int> outputs;
  for (const PortDeclaration& p : block.outputs()) outputs.push_back(p.width);
  block.infer_output_widths(input_widths, outputs);
  Configuration config(input_widths, outputs);
  block.configure(config);
  int offset = 0;
  for (int w : input_widths) {
    inputs_.push_back({offset, w});
    offset += w;
  }
  for (int w : outputs) {
    outputs_.push_back({offset, w});
    offset += w;
  }
  signals.assign(static_cast<std::size_t>(offset), 0.0);
  continuous_state.assign(static_cast<std::size_t>(config.continuous_state_size()), 0.0);
  derivative.assign(continuous_state.size(), 0.0);
  discrete_state.assign(static_cast<std::size_t>(config.discrete_state_size()), 0.0);
  modes.assign(static_cast<std::size_t>(config.mode_count()), 0.0);
  scratch.assign(static_cast<std::size_t>(config.scratch_size()), 0.0);
}

void BlockHarness::set_input(int port, const std::vector<double>& values) {
  if (values.size() != static_cast<std::size_t>(inputs_[port].width)) {
    throw std::invalid_argument("wrong input width");
  }
  std::copy(values.begin(), values.end(), signals.begin() + inputs_[port].offset);
}

double BlockHarness::value(int port, int element) const {
  // A state output is the state itself, as the engine reads it.
  const int state = block_.outputs()[port].state;
  if (state != kNotState) return continuous_state[state + element];
  return signals[outputs_[port].offset + element];
}

Context BlockHarness::context(std::vector<SignalSlice>& ports, detail::Evaluation& evaluation,
                              double t) {
  // Built per call: the vectors may have been reassigned by the test since the last one.
  ports.assign(detail::kSharedStateSlices, {});
  const auto whole = [](const std::vector<double>& v) {
    return SignalSlice{0, static_cast<int>(v.size())};
  };
  const detail::Placement placed = detail::place(
      ports, inputs_, outputs_,
      {whole(continuous_state), whole(discrete_state), whole(modes), whole(scratch), {}});
  evaluation.time = t;
  evaluation.state = continuous_state.data();
  evaluation.derivatives = derivative.data();
  evaluation.signals = signals.data();
  evaluation.discrete_state = discrete_state.data();
  evaluation.modes = modes.data();
  evaluation.scratch = scratch.data();
  return detail::ContextAccess::context(ports.data(), placed, &evaluation);
}

void BlockHarness::initialize(double t) {
  std::vector<SignalSlice> ports;
  detail::Evaluation evaluation;
  InitialContext initial = detail::ContextAccess::initial(context(ports, evaluation, t));
  block_.initialize(initial);
}

void BlockHarness::call(void (Block::*method)(Context&) const, double t) {
  std::vector<SignalSlice> ports;
  detail::Evaluation evaluation;
  Context c = context(ports, evaluation, t);
  (block_.*method)(c);
}

bool BlockHarness::jacobian(BlockJacobian& jacobian, double t) {
  std::vector<SignalSlice> ports;
  detail::Evaluation evaluation;
  const Context c = context(ports, evaluation, t);
  return block_.jacobian(c, jacobian);
}

std::unique_ptr<Block> make_builtin_block(const std::string& type,
                                          const std::map<std::string, std::string>& written) {
  static const BlockRegistry registry = builtin_registry();
  const BlockType* t = registry.find(type);
  if (t == nullptr) throw std::logic_error("no built-in block type " + type);
  BlockDefinition definition;
  definition.type = type;
  definition.name = "test";
  definition.parameters.assign(written.begin(), written.end());
  const ExpressionScope scope;
  return t->factory(detail::evaluate_block_parameters(definition, *t, scope));
}

const CompiledBlock& block_named(const CompiledModel& model, const std::string& name) {
  for (const CompiledBlock& b : model.blocks) {
    if (b.name == name) return b;
  }
  throw std::logic_error("no block " + name);
}

std::vector<double> bounce_times(double h0, double g, double e, int count) {
  std::vector<double> times;
  double t = std::sqrt(2 * h0 / g), v = std::sqrt(2 * g * h0);
  for (int k = 0; k < count; ++k) {
    times.push_back(t);
    v *= e;
    t += 2 * v / g;
  }
  return times;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::logic_error("max_difference of unequal lengths");
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

}  // namespace blockflow::testing
