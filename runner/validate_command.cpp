// blockflow validate DIAGRAM [--verbose]: compile only, and show what was compiled.
#include <algorithm>
#include <cstdio>

#include "commands.h"

namespace blockflow::runner {

void setup_validate(CLI::App& app, ValidateOptions& options) {
  CLI::App* command =
      app.add_subcommand("validate", "compile a diagram and show its blocks and sample times");
  add_diagram_options(*command, options.diagram, true);
  command->add_flag("--verbose,-v", options.verbose, "also show the execution order");
}

int run_validate(const ValidateOptions& options) {
  CompiledModel model;
  if (!load_and_compile(options.diagram, model)) return kBadInput;
  std::size_t name_width = 5, type_width = 4;
  long signals = 0;  // output elements (the signal buffer also holds a copy of the state)
  for (const CompiledBlock& b : model.blocks) {
    name_width = std::max(name_width, b.name.size());
    type_width = std::max(type_width, b.type.size());
    for (const SignalSlice& s : b.outputs) signals += s.width;
  }
  std::printf("%s: %zu blocks, %ld signals, %d continuous and %d discrete states, %zu rates\n",
              model.name.c_str(), model.blocks.size(), signals, model.continuous_state_size,
              model.discrete_state_size, model.rates.size());
  std::printf("simulation: %g s to %g s, solver %s, step %g s\n", model.start_time, model.stop_time,
              model.solver.c_str(), model.step);
  auto print_block = [&](const CompiledBlock& b) {
    std::vector<std::string> widths;
    for (const SignalSlice& s : b.outputs) widths.push_back(std::to_string(s.width));
    std::printf("  %-*s  %-*s  %-24s out %s\n", static_cast<int>(name_width), b.name.c_str(),
                static_cast<int>(type_width), b.type.c_str(), b.sample_time.to_string().c_str(),
                widths.empty() ? "-" : join(widths, ",").c_str());
  };
  std::printf("blocks:\n");
  for (const CompiledBlock& b : model.blocks) print_block(b);
  if (options.verbose) {
    std::printf("execution order:\n");
    int step = 1;
    for (int b : model.execution_order) {
      std::printf("  %3d  %s\n", step++, model.blocks[b].name.c_str());
    }
  }
  return kSuccess;
}

}  // namespace blockflow::runner
