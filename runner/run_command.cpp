// blockflow run DIAGRAM [--out FILE] [--stop T] [--solver NAME] [--step H] [--set N=E]...
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include "blockflow/csv_writer.h"
#include "blockflow/simulator.h"
#include "blockflow/text.h"
#include "commands.h"
#include "external_tools.h"
#include "output_file.h"
#include "plot.h"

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

std::string time_text(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", t);
  return text;
}

// While in scope, SIGINT and SIGTERM stop the simulation at its next major step (with
// SimulationStopped) instead of killing the process, so the rows so far are kept.
class StopOnSignals {
 public:
  explicit StopOnSignals(Simulation& simulation) {
    running_.store(&simulation);
    struct sigaction action {};
    action.sa_handler = &StopOnSignals::handle;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int_);
    sigaction(SIGTERM, &action, &previous_term_);
  }
  ~StopOnSignals() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
    running_.store(nullptr);
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

  // The signal that stopped the run, or 0.
  static int received() { return received_; }

 private:
  static void handle(int signal) {
    received_ = signal;
    if (Simulation* s = running_.load()) s->request_stop();
  }

  static inline std::atomic<Simulation*> running_{nullptr};
  static inline volatile std::sig_atomic_t received_ = 0;
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

const char* signal_name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a request to stop";
}

// The pictures a run draws from its CSV: the diagram's figures and --plot; none (and a
// note why) if the CSV cannot be read back, or the figures alone and gnuplot is missing.
std::vector<PlotRequest> picture_requests(const RunOptions& options, const CompiledModel& model,
                                          const OutputFile& csv) {
  const bool figures = !options.no_figures && !model.figures.empty();
  if (!csv.readable_after()) {
    if (!options.plot.empty() || figures) {
      std::fprintf(stderr, "blockflow: note: no pictures drawn: the CSV goes to %s\n",
                   csv.to_standard_output() ? "standard output"
                                            : (csv.path() + ", which cannot be read back").c_str());
    }
    return {};
  }
  const std::string& path = csv.path();
  const std::size_t slash = path.rfind('/');
  const std::string directory = slash == std::string::npos ? "" : path.substr(0, slash);
  std::vector<PlotRequest> requests;
  // The diagram's figures are a bonus: without gnuplot, a note. --plot was asked for.
  if (figures && options.plot.empty() && find_program("gnuplot", "BLOCKFLOW_GNUPLOT").empty()) {
    std::fprintf(stderr,
                 "blockflow: note: the diagram's figures were not drawn: gnuplot is not "
                 "installed (apt-get install gnuplot-nox)\n");
    return {};
  }
  if (figures) {
    for (const FigureDefinition& figure : model.figures) {
      requests.push_back(figure_request(figure, path, directory));
    }
  }
  if (!options.plot.empty()) {
    PlotRequest all;
    all.csv_files = {path};
    all.panels = {Panel{}};
    all.out = options.plot;
    all.title = model.name;
    requests.push_back(std::move(all));
  }
  return requests;
}

// The pictures, drawn concurrently from the rows kept as the run logged them.
int draw_pictures(const RunOptions& options, const std::vector<PlotRequest>& requests,
                  PictureData& data, StartedGnuplots& gnuplots) {
  if (requests.empty()) return kSuccess;
  const std::vector<std::string> errors = gnuplots.draw(requests, data.series());
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (!errors[i].empty()) {
      std::fprintf(stderr, "%s\n", errors[i].c_str());
      return kSimulationFailed;  // one error line: the first
    }
  }
  if (!options.quiet) {
    for (const PlotRequest& request : requests) {
      std::fprintf(stderr, "drew %s\n",
                   request.out == "-" ? "standard output" : request.out.c_str());
    }
  }
  return kSuccess;
}

}  // namespace

void print_metrics(std::FILE* out, const std::vector<MetricValue>& metrics) {
  std::size_t width = 6;
  for (const MetricValue& m : metrics) width = std::max(width, m.name.size());
  if (metrics.empty()) return;
  std::fprintf(out, "%-*s  %s\n", static_cast<int>(width), "metric", "value");
  for (const MetricValue& m : metrics) {
    std::fprintf(out, "%-*s  %s\n", static_cast<int>(width), m.name.c_str(),
                 std::isnan(m.value) ? "n/a (no sample in its window, or undefined)"
                                     : number_text(m.value).c_str());
  }
}

bool write_metrics_json(const std::string& path, const std::string& diagram,
                        const std::vector<MetricValue>& metrics) {
  auto string = [](const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char escape[8];
        std::snprintf(escape, sizeof escape, "\\u%04x", c);
        out += escape;
      } else {
        out += c;
      }
    }
    return out + "\"";
  };
  std::string json = "{\"diagram\": " + string(diagram) + ", \"metrics\": {";
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    if (i > 0) json += ", ";
    json += string(metrics[i].name) + ": " +
            (std::isnan(metrics[i].value) ? std::string("null") : number_text(metrics[i].value));
  }
  json += "}}\n";
  return OutputFile::write_whole(path, json, "the metrics");
}

void setup_run(CLI::App& app, RunOptions& options) {
  CLI::App* command = app.add_subcommand("run", "simulate a diagram and write its logs as CSV");
  add_diagram_options(*command, options.diagram, true);
  command->add_option("--out,-o", options.out,
                      "the CSV file ('-': standard output; default: <diagram name>.csv); "
                      "written as FILE.partial, renamed to FILE when the run finishes "
                      "(through a symlink; a FIFO or device is written directly)");
  command->add_flag("--quiet,-q", options.quiet, "print nothing but errors");
  command->add_option("--plot", options.plot,
                      "also draw every logged signal into FILE.png, .svg or .pdf (gnuplot; "
                      "'-': a PNG on standard output)");
  command->add_flag("--no-figures", options.no_figures,
                    "do not draw the diagram's <figure>s (drawn next to the CSV by default)");
  command->add_option("--metrics-json", options.metrics_json,
                      "write the diagram's metrics to FILE as JSON ('-': standard output)");
}

int run_run(const RunOptions& options) {
  const Clock::time_point began = Clock::now();
  CompiledModel model;
  if (!load_and_compile(options.diagram, model)) return kBadInput;
  if (!options.quiet) warn_unused_solver_options(options.diagram, model);
  if (model.logs.empty() && model.metrics.empty() && !options.quiet) {
    std::fprintf(stderr,
                 "%s: warning: the diagram has no <log> and no <metric>: the CSV will hold its "
                 "header only (add <log signal=\"BLOCK\"/> for each signal to keep)\n",
                 model.file.c_str());
  }

  const std::string path = options.out.empty() ? model.name + ".csv" : options.out;
  // Two results on standard output would be one unreadable stream.
  const int on_stdout = (path == "-") + (options.plot == "-") + (options.metrics_json == "-");
  if (on_stdout > 1) {
    std::fprintf(stderr,
                 "blockflow: error: only one of --out, --plot and --metrics-json can be '-' "
                 "(standard output)\n");
    return kBadInput;
  }
  OutputFile out(path);
  if (out.open() == nullptr) {
    std::fprintf(stderr, "blockflow: error: cannot write the CSV to %s: %s\n", out.where().c_str(),
                 out.error().empty() ? std::strerror(errno) : out.error().c_str());
    return kBadInput;
  }

  // The pictures' gnuplots start up while the simulation runs, which keeps their data.
  const std::vector<PlotRequest> pictures = picture_requests(options, model, out);
  StartedGnuplots gnuplots(pictures.size());
  PictureData picture_data(pictures, out.path(), model.start_time, model.stop_time);

  int status = kSuccess;
  std::string why;  // the run did not finish: why, for the last line of the .partial
  RunSummary summary;
  long rows = 0;
  {  // the writer gone before the file is closed: its destructor flushes the stream
    CsvWriter csv(out.stream());
    BothSinks csv_and_pictures(csv, picture_data);
    LogSink& sink = pictures.empty() ? static_cast<LogSink&>(csv) : csv_and_pictures;
    Simulation simulation(model);
    ProgressBar progress(model.start_time, model.stop_time, began);
    try {
      const StopOnSignals signals(simulation);
      summary = simulation.run(&sink, std::ref(progress));
    } catch (const SimulationStopped& e) {
      const int signal = StopOnSignals::received();
      why = std::string("interrupted by ") + signal_name(signal) + " at t = " + time_text(e.time());
      status = 128 + signal;
    } catch (const SimulationError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      why = std::string(e.what()) + " (the run stopped at t = " + time_text(e.time()) + ")";
      status = kSimulationFailed;
    }
    if (!csv.flush()) {
      std::fprintf(stderr, "blockflow: error: writing the CSV to %s failed\n", out.where().c_str());
      if (why.empty()) why = "writing the CSV failed";
      status = status == kSuccess ? kSimulationFailed : status;
    }
    rows = csv.rows();
  }
  if (!why.empty()) {
    // The last line says why, in the .partial as in a pipe: no reader takes it for whole.
    std::fprintf(out.stream(), "# blockflow: incomplete: %s\n", why.c_str());
    const std::string where = out.where();
    out.keep_partial();
    std::fprintf(stderr, "blockflow: %s; %s holds the %ld %s before it%s\n",
                 status > 128 ? why.c_str() : "the simulation did not finish", where.c_str(), rows,
                 rows == 1 ? "row" : "rows",
                 out.kind() == OutputFile::Kind::kReplace
                     ? (" and " + path + " was not written").c_str()
                     : ", then a last line saying it is incomplete");
    return status;
  }
  const std::string partial = out.where();
  if (!out.commit()) {
    std::fprintf(stderr, "blockflow: error: writing the CSV to %s failed: %s\n", partial.c_str(),
                 std::strerror(errno));
    return kSimulationFailed;
  }
  if (!options.quiet) {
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
    if (summary.events > 0) solver += ", " + std::to_string(summary.events) + " events";
    if (!model.algebraic_loops.empty()) {
      solver += "; algebraic loops: " + std::to_string(summary.algebraic_solves) + " solves, " +
                std::to_string(summary.newton_iterations) + " Newton iterations";
    }
    std::string stopped;
    if (!summary.stopped_by.empty()) {
      char at[32];
      std::snprintf(at, sizeof at, "%.17g", summary.end_time);
      stopped = " (stopped by block '" + summary.stopped_by + "' at t = " + at + ")";
    }
    std::fprintf(stderr,
                 "%s: simulated %g s to %g s%s in %ld major steps (%s) in %.3f s; wrote %ld "
                 "rows to %s\n",
                 model.name.c_str(), model.start_time, summary.end_time, stopped.c_str(),
                 summary.major_steps, solver.c_str(), seconds_since(began), summary.rows,
                 out.where().c_str());
    // The metrics are results: on standard output, unless something else is there.
    print_metrics(on_stdout > 0 ? stderr : stdout, summary.metrics);
  }
  if (!options.metrics_json.empty() &&
      !write_metrics_json(options.metrics_json, model.name, summary.metrics)) {
    return kSimulationFailed;
  }
  return draw_pictures(options, pictures, picture_data, gnuplots);
}

}  // namespace blockflow::runner
