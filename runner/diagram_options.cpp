#include <cstdio>
#include <cstdlib>

#include "blockflow/diagram.h"
#include "blockflow/plugin_loader.h"
#include "commands.h"
#include "library.h"

namespace blockflow::runner {

void add_plugin_option(CLI::App& command, std::vector<std::string>& plugins) {
  command
      .add_option("--plugin", plugins,
                  "load block types from a shared library (repeatable; also every *.so in "
                  "the directories of BLOCKFLOW_PLUGIN_PATH)")
      ->allow_extra_args(false);  // one file each: `--plugin P diagram.xml` keeps its diagram
}

BlockRegistry make_registry(const std::vector<std::string>& plugins) {
  BlockRegistry registry = builtin_registry();
  if (const char* path = std::getenv("BLOCKFLOW_PLUGIN_PATH")) {
    for (const std::string& file : plugins_on_path(path)) load_plugin(registry, file);
  }
  for (const std::string& file : plugins) load_plugin(registry, file);
  return registry;
}

void add_diagram_options(CLI::App& command, DiagramOptions& options, bool simulation_options) {
  command.add_option("diagram", options.diagram, "the diagram file (XML)")->required();
  add_plugin_option(command, options.plugins);
  command.add_option("--set", options.sets, "override a diagram parameter: NAME=EXPR")
      ->allow_extra_args(false);
  command.add_option("--algebraic-loops", options.algebraic_loops,
                     "solve (by Newton's method, the default) or error (refuse the diagram)");
  if (simulation_options) {
    command.add_option("--stop", options.stop, "stop time [s] (expression)");
    command.add_option("--solver", options.solver,
                       "euler, heun, rk4 (fixed step); bs23, dopri5, rosenbrock23, cvode, "
                       "cvode_adams, ida (error control)");
    command.add_option("--step", options.step, "the fixed-step solvers' step [s] (expression)");
    command.add_option("--rtol", options.rtol, "relative tolerance of error-controlled solvers");
    command.add_option("--atol", options.atol, "absolute tolerance (one, or one per state)");
    command.add_option("--max-step", options.max_step,
                       "the longest step of error-controlled solvers [s] (expression)");
    command.add_option("--max-order", options.max_order,
                       "the highest order of cvode and ida (1 to 5) and cvode_adams (1 to 12)");
    command.add_flag("--force", options.force, "run even when it would take over 1e9 steps");
  }
}

CompileOptions compile_options_of(const DiagramOptions& options) {
  CompileOptions compile_options;
  for (const std::string& set : options.sets) {
    const std::size_t eq = set.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw DiagramError(SourceLocation::command_line(),
                         "--set expects NAME=EXPR, got '" + set + "'");
    }
    compile_options.parameter_overrides.push_back({set.substr(0, eq), set.substr(eq + 1)});
  }
  if (!options.stop.empty()) compile_options.stop = options.stop;
  if (!options.solver.empty()) compile_options.solver = options.solver;
  if (!options.step.empty()) compile_options.step = options.step;
  if (!options.rtol.empty()) compile_options.rtol = options.rtol;
  if (!options.atol.empty()) compile_options.atol = options.atol;
  if (!options.max_step.empty()) compile_options.max_step = options.max_step;
  if (!options.max_order.empty()) compile_options.max_order = options.max_order;
  if (!options.algebraic_loops.empty()) compile_options.algebraic_loops = options.algebraic_loops;
  compile_options.force = options.force;
  return compile_options;
}

CompiledModel load_and_compile(const DiagramOptions& options) {
  const CompileOptions compile_options = compile_options_of(options);
  const BlockRegistry registry = make_registry(options.plugins);
  return compile(load_diagram_file(options.diagram), registry, compile_options);
}

void warn_unused_solver_options(const DiagramOptions& options, const CompiledModel& model) {
  if (!options.max_order.empty() && model.solver != "cvode" && model.solver != "cvode_adams" &&
      model.solver != "ida") {
    std::fprintf(stderr,
                 "blockflow: warning: --max-order is for cvode, cvode_adams and ida, not %s\n",
                 model.solver.c_str());
  }
  if (is_error_controlled(model.solver)) {
    if (!options.step.empty()) {
      std::fprintf(stderr,
                   "blockflow: warning: --step is for the fixed-step solvers; %s takes steps of "
                   "its own (--max-step bounds them)\n",
                   model.solver.c_str());
    }
    return;
  }
  std::vector<std::string> unused;
  if (!options.rtol.empty()) unused.push_back("--rtol");
  if (!options.atol.empty()) unused.push_back("--atol");
  if (!options.max_step.empty()) unused.push_back("--max-step");
  if (unused.empty()) return;
  std::fprintf(stderr,
               "blockflow: warning: %s %s for the error-controlled solvers; %s takes fixed steps "
               "(--step)\n",
               join(unused, ", ").c_str(), unused.size() == 1 ? "is" : "are", model.solver.c_str());
}

void print_warnings(const CompiledModel& model) {
  for (const CompileWarning& w : model.warnings) {
    std::fprintf(stderr, "%s: warning: %s\n", w.where.to_string().c_str(), w.message.c_str());
  }
}

bool load_and_compile(const DiagramOptions& options, CompiledModel& model) {
  try {
    model = load_and_compile(options);
    print_warnings(model);
    return true;
  } catch (const DiagramError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
}

}  // namespace blockflow::runner
