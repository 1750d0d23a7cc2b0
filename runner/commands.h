// The runner's subcommands: each has an options struct, a setup_* that declares its
// command-line options and a run_* that does the work and returns the exit status.
#pragma once

#include <cstdint>
#include <cstdio>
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
  std::vector<std::string> plugins;                                 // shared libraries to load
  std::vector<std::string> sets;                                    // NAME=EXPR
  std::string stop, solver, step, rtol, atol, max_step, max_order;  // empty: as the diagram says
  std::string algebraic_loops;  // "solve", "error"; empty: the diagram's
  bool force = false;
};
void add_diagram_options(CLI::App& command, DiagramOptions& options, bool simulation_options);
// The compile options the command line asks for; throws DiagramError for a bad --set.
CompileOptions compile_options_of(const DiagramOptions& options);
// The compiler's warnings, one line each on stderr (even under --quiet: a solved algebraic
// loop changes what a run costs and may hide a modelling error).
void print_warnings(const CompiledModel& model);
// Loads and compiles; throws DiagramError.
CompiledModel load_and_compile(const DiagramOptions& options);
// The same, printing a DiagramError (a line per fault); false then.
bool load_and_compile(const DiagramOptions& options, CompiledModel& model);
// A warning for each solver option given that the model's solver does not use (--step
// under an error-controlled solver, --rtol, --atol, --max-step under a fixed-step one).
void warn_unused_solver_options(const DiagramOptions& options, const CompiledModel& model);

struct RunOptions {
  DiagramOptions diagram;
  std::string out;  // empty: <diagram name>.csv; "-": standard output
  bool quiet = false;
  std::string plot;          // draw every logged signal into this picture
  bool no_figures = false;   // skip the diagram's <figure>s
  std::string metrics_json;  // write the metrics here
};
void setup_run(CLI::App& app, RunOptions& options);
int run_run(const RunOptions& options);
// A run's metrics as a two-column table; nothing when there are none.
void print_metrics(std::FILE* out, const std::vector<MetricValue>& metrics);
// {"diagram": NAME, "metrics": {"a": 1.5, "b": null}}; false (and a message) on failure.
bool write_metrics_json(const std::string& path, const std::string& diagram,
                        const std::vector<MetricValue>& metrics);

struct ValidateOptions {
  DiagramOptions diagram;
  bool verbose = false;
};
void setup_validate(CLI::App& app, ValidateOptions& options);
int run_validate(const ValidateOptions& options);

struct PlotOptions {
  std::vector<std::string> csv_files;
  std::vector<std::string> panels;   // each "a,b": one panel
  std::vector<std::string> yranges;  // "LO:HI": one for every panel, or one per panel
  std::string out, title, ylabel;
  std::string format;  // png, svg or pdf; "": from out
  int width = 1000, height = 0;
};
void setup_plot(CLI::App& app, PlotOptions& options);
int run_plot(const PlotOptions& options);

struct GraphOptions {
  DiagramOptions diagram;
  std::string out;  // empty or "-": DOT on standard output
  bool flatten = false;
};
void setup_graph(CLI::App& app, GraphOptions& options);
int run_graph(const GraphOptions& options);

struct SweepOptions {
  DiagramOptions diagram;
  std::vector<std::string> vary;  // NAME=a:step:b, NAME=a:b (--samples) or NAME=v1,v2,...
  bool grid = false, zip = false;
  long samples = 0;  // > 0: that many random points
  std::uint64_t seed = 1;
  int jobs = 0;  // 0: every core
  std::string out = "sweep.csv";
  bool quiet = false;
};
void setup_sweep(CLI::App& app, SweepOptions& options);
int run_sweep(const SweepOptions& options);

struct BlocksOptions {
  std::string type;       // empty: list them all
  bool markdown = false;  // every type's reference, as docs/blocks.md shows
  std::vector<std::string> plugins;
};
void setup_blocks(CLI::App& app, BlocksOptions& options);
int run_blocks(const BlocksOptions& options);

struct ExportFmuOptions {
  std::string diagram;
  std::string out;
  std::string fmi_version = "2";
  std::string interface = "cs";
};
void setup_export_fmu(CLI::App& app, ExportFmuOptions& options);
int run_export_fmu(const ExportFmuOptions& options);

}  // namespace blockflow::runner
