// blockflow sweep DIAGRAM --vary NAME=SPEC... [--grid|--zip|--samples N --seed S]
//                 [--jobs N] [--out sweep.csv] [run's options]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "blockflow/simulator.h"
#include "commands.h"
#include "output_file.h"
#include "sweep.h"

namespace blockflow::runner {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// "[#####     ] 12/40 runs, 3 s left" on a terminal, at most ten times a second.
class SweepProgress {
 public:
  SweepProgress(std::size_t total, bool enabled)
      : total_(total), began_(Clock::now()), enabled_(enabled && isatty(STDERR_FILENO) != 0) {}
  ~SweepProgress() {
    if (shown_) std::fputs("\r\033[K", stderr);
  }
  void operator()(std::size_t done) {
    if (!enabled_) return;
    const double elapsed = seconds_since(began_);
    if (done < total_ && elapsed - last_ < 0.1) return;
    last_ = elapsed;
    const double fraction = static_cast<double>(done) / static_cast<double>(total_);
    const int filled = static_cast<int>(fraction * 30);
    const double left = done > 0 ? elapsed / fraction - elapsed : 0;
    std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu runs, %.0f s left\033[K", filled,
                 "##############################", 30 - filled, "", done, total_, left);
    shown_ = true;
  }

 private:
  std::size_t total_;
  Clock::time_point began_;
  bool enabled_;
  bool shown_ = false;
  double last_ = -1;
};

}  // namespace

void setup_sweep(CLI::App& app, SweepOptions& options) {
  CLI::App* command = app.add_subcommand(
      "sweep", "run a diagram over combinations of parameter values, in parallel");
  add_diagram_options(*command, options.diagram, true);
  command
      ->add_option("--vary", options.vary,
                   "NAME=a:step:b, NAME=v1,v2,... or (with --samples) NAME=a:b; repeatable")
      ->required();
  auto* grid = command->add_flag("--grid", options.grid, "every combination (the default)");
  auto* zip = command->add_flag("--zip", options.zip, "the i-th value of every --vary together");
  auto* samples = command->add_option("--samples", options.samples,
                                      "N random points: uniform in each range, or one of a list");
  grid->excludes(zip)->excludes(samples);
  zip->excludes(samples);
  command->add_option("--seed", options.seed, "the random points' seed (default 1)")
      ->needs(samples);
  command->add_option("--jobs,-j", options.jobs, "threads (default: every core)")
      ->check(CLI::Range(1, 4096));
  command->add_option("--out,-o", options.out,
                      "the CSV: one row per run, the varied values, the metrics and a status "
                      "(default sweep.csv; '-': standard output)");
  command->add_flag("--quiet,-q", options.quiet, "print nothing but errors");
}

int run_sweep(const SweepOptions& options) {
  const Clock::time_point began = Clock::now();
#ifdef BLOCKFLOW_WITH_MPI
  // Under mpirun every rank reads the same command line; rank 0 alone speaks.
  if (launched_by_mpi() && launcher_rank() != 0) std::freopen("/dev/null", "w", stderr);
#endif
  SweepJob job;
  DiagramDefinition diagram;
  BlockRegistry registry;
  try {
    std::vector<Variation> variations;
    for (const std::string& text : options.vary) variations.push_back(parse_variation(text));
    for (const Variation& v : variations) job.names.push_back(v.name);
    const Combination combination = options.samples > 0 ? Combination::kSamples
                                    : options.zip       ? Combination::kZip
                                                        : Combination::kGrid;
    job.points = sweep_points(variations, combination, options.samples, options.seed);
  } catch (const SweepError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  }
  try {
    job.options = compile_options_of(options.diagram);
    registry = make_registry(options.diagram.plugins);
    diagram = load_diagram_file(options.diagram.diagram);
    job.diagram = &diagram;
    job.registry = &registry;
    // The first point first: a typo in a name, or a diagram that does not compile, is one
    // error line, not a CSV of failures.
    const CompiledModel model = compile(diagram, registry, point_options(job, 0));
    print_warnings(model);  // once, for the first point's model
    if (!options.quiet) warn_unused_solver_options(options.diagram, model);
    for (const CompiledMetric& m : model.metrics) job.metric_names.push_back(m.name);
    if (job.metric_names.empty() && !options.quiet) {
      std::fprintf(stderr,
                   "%s: note: the diagram declares no <metric>; the CSV will hold the "
                   "varied values and each run's status only\n",
                   options.diagram.diagram.c_str());
    }
  } catch (const DiagramError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kBadInput;
  }

  std::vector<RunResult> results;
  int threads = options.jobs > 0
                    ? options.jobs
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string where = std::to_string(threads) + (threads == 1 ? " thread" : " threads");
  {
    SweepProgress progress(job.points.size(), !options.quiet);
#ifdef BLOCKFLOW_WITH_MPI
    if (launched_by_mpi()) {
      int rank = 0;
      results = run_points_mpi(job, rank, std::ref(progress));
      if (rank != 0) return kSuccess;  // rank 0 writes the CSV and reports
      where = "MPI ranks";
    } else {
      results = run_points(job, threads, std::ref(progress));
    }
#else
    results = run_points(job, threads, std::ref(progress));
#endif
  }
  if (!OutputFile::write_whole(options.out, sweep_csv(job, results), "the sweep's CSV")) {
    return kSimulationFailed;
  }
  std::size_t failed = 0;
  for (const RunResult& r : results) failed += r.status != "ok";
  if (!options.quiet) {
    std::fprintf(stderr, "%s: %zu runs (%zu failed) on %s in %.3f s; wrote %s\n",
                 diagram.name.c_str(), results.size(), failed, where.c_str(), seconds_since(began),
                 options.out == "-" ? "standard output" : options.out.c_str());
  }
  if (failed > 0) {
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (results[i].status == "ok") continue;
      std::fprintf(stderr, "blockflow: run %zu failed: %s\n", i + 1, results[i].status.c_str());
      break;  // the first; every one is in the CSV's status column
    }
    return kSimulationFailed;
  }
  return kSuccess;
}

}  // namespace blockflow::runner
