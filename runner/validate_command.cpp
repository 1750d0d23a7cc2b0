// blockflow validate DIAGRAM [--verbose]: compile only, and show what was compiled.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "blockflow/solver.h"
#include "blockflow/text.h"

#include "commands.h"

namespace blockflow::runner {
namespace {

std::string plural(long n, const std::string& word) {
  return n == 1 ? word : word + "s";
}

std::string g_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// What the run will use: an error-controlled solver's tolerances, a fixed step's size.
std::string solver_text(const CompiledModel& model) {
  std::string text = "solver " + model.solver;
  if (!is_error_controlled(model.solver)) {
    text += ", step " + g_text(model.step) + " s";
    if (model.zero_crossing_size > 0) text += " (zero crossings not located: a fixed step)";
    return text;
  }
  if (model.continuous_state_size == 0) {
    // Nothing to integrate: the continuous blocks are computed on the step's grid.
    return text + " (no continuous state: major steps every " + g_text(model.step) + " s)";
  }
  const SolverSettings& s = model.solver_settings;
  std::vector<std::string> atol;
  for (double a : s.atol) atol.push_back(g_text(a));
  text += " (error control: rtol " + g_text(s.rtol) + ", atol " + join(atol, " ");
  if (std::isfinite(s.max_step)) text += ", max step " + g_text(s.max_step) + " s";
  if (s.initial_step > 0) text += ", first step " + g_text(s.initial_step) + " s";
  // The order the run uses: BDF's at most 5, and none for the other solvers.
  const int highest = model.solver == "cvode" || model.solver == "ida" ? 5
                      : model.solver == "cvode_adams"                  ? 12
                                                                       : 0;
  if (s.max_order > 0 && highest > 0) {
    text += ", order at most " + std::to_string(std::min(s.max_order, highest));
  }
  text += model.zero_crossing_size == 0 ? ""
          : model.zero_crossings        ? ", zero crossings located"
                                        : ", zero crossings off";
  return text + ")";
}

}  // namespace

void setup_validate(CLI::App& app, ValidateOptions& options) {
  CLI::App* command =
      app.add_subcommand("validate", "compile a diagram and show its blocks and sample times");
  add_diagram_options(*command, options.diagram, true);
  command->add_flag("--verbose,-v", options.verbose, "also show the execution order");
}

int run_validate(const ValidateOptions& options) {
  CompiledModel model;
  if (!load_and_compile(options.diagram, model)) return kBadInput;
  warn_unused_solver_options(options.diagram, model);
  std::size_t name_width = 5, type_width = 4;
  long signals = 0;  // output elements (the signal buffer also holds a copy of the state)
  for (const CompiledBlock& b : model.blocks) {
    name_width = std::max(name_width, b.name.size());
    type_width = std::max(type_width, b.type.size());
    for (const SignalSlice& s : b.outputs) signals += s.width;
  }
  const int discrete = model.discrete_state_size, modes = model.mode_count;
  std::string counts = std::to_string(model.blocks.size()) + " " +
                       plural(static_cast<long>(model.blocks.size()), "block") + ", " +
                       std::to_string(signals) + " " + plural(signals, "signal") + ", " +
                       std::to_string(model.continuous_state_size) + " continuous and " +
                       std::to_string(discrete) + " discrete " + plural(discrete, "state");
  if (modes > 0) counts += ", " + std::to_string(modes) + " " + plural(modes, "mode");
  if (model.zero_crossing_size > 0) {
    counts += ", " + std::to_string(model.zero_crossing_size) + " zero-crossing " +
              plural(model.zero_crossing_size, "function");
  }
  const long rates = static_cast<long>(model.rates.size());
  counts += ", " + std::to_string(rates) + " " + plural(rates, "rate");
  std::printf("%s: %s\n", model.name.c_str(), counts.c_str());
  std::printf("simulation: %g s to %g s, %s\n", model.start_time, model.stop_time,
              solver_text(model).c_str());
  auto print_block = [&](const CompiledBlock& b) {
    std::vector<std::string> widths;
    for (const SignalSlice& s : b.outputs) widths.push_back(std::to_string(s.width));
    // A triggered subsystem's block runs at its trigger (at the continuous rate, gated).
    const int g = b.conditional_subsystem;
    const bool triggered = g >= 0 && model.conditional_subsystems[g].trigger.has_value();
    const std::string rate = triggered ? "triggered" : b.sample_time.to_string();
    std::printf("  %-*s  %-*s  %-24s out %s\n", static_cast<int>(name_width), b.name.c_str(),
                static_cast<int>(type_width), b.type.c_str(), rate.c_str(),
                widths.empty() ? "-" : join(widths, ",").c_str());
  };
  std::printf("blocks:\n");
  for (const CompiledBlock& b : model.blocks) print_block(b);
  // Solved by Newton's method, but under a DAE solver a continuous loop, which it integrates.
  const bool dae_solver = integrates_algebraic_variables(model.solver);
  if (!model.algebraic_loops.empty()) {
    std::printf("algebraic loops (%s):\n",
                dae_solver ? "integrated where marked, else solved by Newton's method"
                           : "solved by Newton's method");
  }
  for (const AlgebraicLoop& loop : model.algebraic_loops) {
    std::vector<std::string> cuts;
    for (const PortRef& cut : loop.cuts) {
      const CompiledBlock& b = model.blocks[cut.block];
      cuts.push_back(b.name + "." + b.block->outputs()[cut.port].name);
    }
    // Under ida a continuous loop's unknowns are its algebraic variables, solved only for rows.
    const bool integrated = loop.algebraic_offset >= 0 && dae_solver;
    std::printf("  %s: %d unknown%s, at %s%s\n", loop.names.c_str(), loop.elements,
                loop.elements == 1 ? "" : "s", join(cuts, ", ").c_str(),
                integrated ? (" (" + model.solver + "'s algebraic variables)").c_str() : "");
  }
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
