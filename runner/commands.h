// The runner's subcommands: each has an options struct, a setup_* that declares its
// command-line options and a run_* that does the work and returns the exit status.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "blockflow/compiler.h"
#include "blockflow/model.h"
#include "blockflow/registry.h"

namespace blockflow::runner {

// Exit statuses.
inline constexpr int kSuccess = 0;
inline constexpr int kSimulationFailed = 1;
inline constexpr int kBadInput = 2;

// --plugin FILE (repeatable), for every command that needs block types.
void add_plugin_option(CLI::App& command, std::vector<std::string>& plugins);
// The built-in blocks, then every plugin on BLOCKFLOW_PLUGIN_PATH, then `plugins`. Throws
// DiagramError naming the plugin file at fault.
BlockRegistry make_registry(const std::vector<std::string>& plugins);

// Options shared by the commands that compile a diagram.
struct DiagramOptions {
  std::string diagram;
  std::vector<std::string> plugins;            // shared libraries to load
  std::vector<std::string> sets;               // NAME=EXPR
  std::string stop, solver, step, rtol, atol;  // empty: as the diagram says
  bool force = false;
};
void add_diagram_options(CLI::App& command, DiagramOptions& options, bool simulation_options);
// Loads and compiles; throws DiagramError.
CompiledModel load_and_compile(const DiagramOptions& options);
// The same, printing a DiagramError as its one line; false then.
bool load_and_compile(const DiagramOptions& options, CompiledModel& model);

struct RunOptions {
  DiagramOptions diagram;
  std::string out;  // empty: <diagram name>.csv; "-": standard output
  bool quiet = false;
};
void setup_run(CLI::App& app, RunOptions& options);
int run_run(const RunOptions& options);

struct ValidateOptions {
  DiagramOptions diagram;
  bool verbose = false;
};
void setup_validate(CLI::App& app, ValidateOptions& options);
int run_validate(const ValidateOptions& options);

struct BlocksOptions {
  std::string type;  // empty: list them all
  std::vector<std::string> plugins;
};
void setup_blocks(CLI::App& app, BlocksOptions& options);
int run_blocks(const BlocksOptions& options);

}  // namespace blockflow::runner
