// blockflow run DIAGRAM [--out FILE] [--stop T] [--solver NAME] [--step H] [--set N=E]...
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "blockflow/simulator.h"
#include "commands.h"

namespace blockflow::runner {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A progress bar on a terminal, shown only once a run has taken more than a second.
class ProgressBar {
 public:
  ProgressBar(double start, double stop, Clock::time_point began)
      : start_(start), stop_(stop), began_(began), enabled_(isatty(STDERR_FILENO) != 0) {}
  ~ProgressBar() {
    if (shown_) std::fputs("\r\033[K", stderr);
  }
  void operator()(double t) {
    if (!enabled_ || seconds_since(began_) < 1.0) return;
    const double fraction = stop_ > start_ ? (t - start_) / (stop_ - start_) : 1.0;
    const int filled = static_cast<int>(fraction * 30);
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%  t = %g", filled, "##############################",
                 30 - filled, "", static_cast<int>(fraction * 100), t);
    shown_ = true;
  }

 private:
  double start_, stop_;
  Clock::time_point began_;
  bool enabled_;
  bool shown_ = false;
};

}  // namespace

void setup_run(CLI::App& app, RunOptions& options) {
  CLI::App* command = app.add_subcommand("run", "simulate a diagram and write its logs as CSV");
  add_diagram_options(*command, options.diagram, true);
  command->add_option("--out,-o", options.out,
                      "the CSV file ('-': standard output; default: <diagram name>.csv)");
  command->add_flag("--quiet,-q", options.quiet, "no summary line");
}

int run_run(const RunOptions& options) {
  const Clock::time_point began = Clock::now();
  CompiledModel model;
  if (!load_and_compile(options.diagram, model)) return kBadInput;

  const bool to_stdout = options.out == "-";
  const std::string path = options.out.empty() ? model.name + ".csv" : options.out;
  std::FILE* file = to_stdout ? stdout : std::fopen(path.c_str(), "w");
  if (file == nullptr) {
    std::fprintf(stderr, "%s: error: cannot write the CSV file\n", path.c_str());
    return kBadInput;
  }
  const char* shown_path = to_stdout ? "standard output" : path.c_str();

  int status = kSuccess;
  RunSummary summary;
  {
    CsvWriter csv(file);
    Simulation simulation(model);
    ProgressBar progress(model.start_time, model.stop_time, began);
    try {
      summary = simulation.run(&csv, std::ref(progress));
    } catch (const SimulationError& e) {
      csv.flush();
      std::fprintf(stderr, "%s\n", e.what());
      std::fprintf(stderr,
                   "blockflow: the simulation stopped at t = %.17g; %s holds the %ld rows "
                   "before it and is incomplete\n",
                   e.time(), shown_path, csv.rows());
      status = kSimulationFailed;
    }
    if (!csv.flush()) {
      std::fprintf(stderr, "%s: error: writing the CSV failed\n", shown_path);
      status = kSimulationFailed;
    }
  }
  if (!to_stdout && std::fclose(file) != 0 && status == kSuccess) {
    std::fprintf(stderr, "%s: error: writing the CSV failed\n", shown_path);
    status = kSimulationFailed;
  }
  if (status == kSuccess && !options.quiet) {
    const SolverStats& st = summary.solver;
    std::string solver = "solver " + model.solver + ": " + std::to_string(st.evaluations) +
                         " derivative evaluations";
    if (is_error_controlled(model.solver)) {
      solver += ", " + std::to_string(st.accepted) + " steps accepted, " +
                std::to_string(st.rejected) + " rejected";
      if (st.jacobians > 0) {
        solver += ", " + std::to_string(st.jacobians) + " Jacobians, " +
                  std::to_string(st.factorizations) + " LU factorisations";
      }
      solver += ", " + std::to_string(summary.zero_crossings) + " zero crossings";
    }
    std::fprintf(stderr,
                 "%s: simulated %g s to %g s in %ld major steps (%s) in %.3f s; wrote %ld rows "
                 "to %s\n",
                 model.name.c_str(), model.start_time, summary.end_time, summary.major_steps,
                 solver.c_str(), seconds_since(began), summary.rows, shown_path);
  }
  return status;
}

}  // namespace blockflow::runner
