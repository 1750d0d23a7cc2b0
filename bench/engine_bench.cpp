// The engine against hand-written C++ (issue: performance). One workload per process, so
// that the peak RSS printed is the workload's own:
//   engine_bench w1 | w1-floor | w2 | w4 | w4-format | lags N | scale chain|fan N [whole]
//                | scale-ratio chain|fan N1 N2 | subsystems N | ode
//   engine_bench write-lags N FILE: writes the lag chain's diagram (no timing)
// Each prints one CSV line: workload,engine_s,twin_s,ratio,steps_per_s,peak_rss_mib,check
// Times are medians of 7 repetitions (3 for the scale runs), a ratio the median of
// the ratios of runs made in turns; "check" is the agreement the run was checked to.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "blockflow/compiler.h"
#include "blockflow/csv_writer.h"
#include "blockflow/diagram.h"
#include "blockflow/simulator.h"
#include "blockflow/text.h"
#include "library.h"
#include "paper_twins.h"

using namespace blockflow;

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kRepetitions = 7;

double seconds_of(const std::function<void()>& work) {
  const auto began = Clock::now();
  work();
  return std::chrono::duration<double>(Clock::now() - began).count();
}

// The calling thread's CPU time for `work`.
double thread_cpu_seconds_of(const std::function<void()>& work) {
  const auto now = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  const double began = now();
  work();
  return now() - began;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double median_seconds(int repetitions, const std::function<void()>& work) {
  std::vector<double> times;
  for (int i = 0; i < repetitions; ++i) times.push_back(seconds_of(work));
  return median(times);
}

// Two pieces of work timed in turns, so that a slow spell of a shared machine falls on
// both: the median of each, and the median of the ratios of the pairs.
struct Comparison {
  double first, second, ratio;
};
Comparison compare(int repetitions, const std::function<void()>& first,
                   const std::function<void()>& second) {
  std::vector<double> a, b, ratios;
  for (int i = 0; i < repetitions; ++i) {
    a.push_back(seconds_of(first));
    b.push_back(seconds_of(second));
    ratios.push_back(a.back() / b.back());
  }
  return {median(a), median(b), median(ratios)};
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

CompiledModel compile_file(const std::string& path, const CompileOptions& options) {
  const BlockRegistry registry = builtin_registry();
  return compile(load_diagram_file(path), registry, options);
}

CompiledModel compile_text(const std::string& xml) {
  const BlockRegistry registry = builtin_registry();
  return compile(load_diagram_text(xml, "generated.xml"), registry);
}

// Runs the model, its CSV in memory; returns the CSV text.
std::string run_to_memory(const CompiledModel& model, RunSummary* summary = nullptr,
                          const SimulationOptions& options = {}) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&buffer, &size);
  {
    CsvWriter csv(memory);
    Simulation simulation(model, options);
    const RunSummary s = simulation.run(&csv);
    if (summary) *summary = s;
  }
  std::fclose(memory);
  std::string text(buffer, size);
  std::free(buffer);
  return text;
}

// max |column| over the rows with a value.
double max_abs(const SignalTable& table, const std::string& column) {
  const int c = table.find(column);
  double worst = 0;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    if (!std::isnan(table.at(r, c))) worst = std::max(worst, std::abs(table.at(r, c)));
  }
  return worst;
}

// `ratio`: of the engine to the twin, 0 for a workload without one.
void report(const std::string& workload, double engine, double twin, double ratio, double steps,
            const std::string& check) {
  char twin_text[32] = "", ratio_text[32] = "";
  if (twin > 0) std::snprintf(twin_text, sizeof twin_text, "%.4f", twin);
  if (ratio > 0) std::snprintf(ratio_text, sizeof ratio_text, "%.3f", ratio);
  std::printf("%s,%.4f,%s,%s,%.4g,%.1f,%s\n", workload.c_str(), engine, twin_text, ratio_text,
              steps / engine, peak_rss_mib(), check.c_str());
}

// W1 / W2: a paper diagram over 100 s against its twin; both must give the same max |e|.
// Both keep their samples in memory (formatting text is W4's subject).
using Twin = std::vector<twins::Sample> (*)(const twins::Experiment&);
int paper(const std::string& workload, const std::string& diagram, Twin twin_of,
          const char* twin_name = "twin") {
  CompileOptions options;
  options.stop = "100";
  const CompiledModel model = compile_file(std::string(BLOCKFLOW_SOURCE_DIR) + diagram, options);
  twins::Experiment x;
  x.stop = 100;
  SignalTable table;
  std::vector<twins::Sample> twin;
  RunSummary summary;
  const Comparison timing = compare(
      kRepetitions,
      [&] {
        Simulation simulation(model);
        summary = simulation.run(&table);
      },
      [&] { twin = twin_of(x); });
  double twin_max = 0;
  for (const twins::Sample& s : twin) twin_max = std::max(twin_max, std::abs(s.e));
  const double engine_max = max_abs(table, "e");
  const double difference = std::abs(engine_max - twin_max);
  char check[128];
  std::snprintf(check, sizeof check, "max|e| %.12f vs %s: diff %.1e", engine_max, twin_name,
                difference);
  report(workload, timing.first, timing.second, timing.ratio,
         static_cast<double>(summary.major_steps), check);
  return difference <= 1e-12 ? 0 : 1;
}

// W4's logs: theta, omega, u and e at every plant step.
void log_w4_signals(DiagramDefinition& d) {
  d.logs = {{"plant.theta", "theta", "", d.where},
            {"plant.omega", "omega", "", d.where},
            {"u", "u", "", d.where},
            {"e", "e", "", d.where}};
}

// W4: W1 logging theta, omega, u and e at every plant step (1 000 000 rows) to a file,
// against W1 without any log.
int logging() {
  CompileOptions options;
  options.stop = "100";
  std::string path = std::string(BLOCKFLOW_SOURCE_DIR) + "/diagrams/pid_lugre.xml";
  const BlockRegistry registry = builtin_registry();
  DiagramDefinition d = load_diagram_file(path);
  d.figures.clear();  // they draw the logs replaced below
  const CompiledModel quiet = compile(d, registry, options);
  log_w4_signals(d);
  const CompiledModel logged = compile(d, registry, options);
  RunSummary summary;
  // A new file each time: truncating the last one could wait for its write-back.
  std::vector<std::string> files;
  long rows = 0;
  const Comparison timing = compare(
      kRepetitions,
      [&] {
        std::string file = "/tmp/blockflow_bench_w4_";  // appended: g++ 12 warns on a + b + c
        file += std::to_string(files.size());
        file += ".csv";
        files.push_back(file);
        std::FILE* f = std::fopen(files.back().c_str(), "w");
        {
          CsvWriter csv(f);
          Simulation s(logged);
          rows = s.run(&csv).rows;
        }
        std::fclose(f);
      },
      [&] {
        Simulation s(quiet);
        summary = s.run(nullptr);
      });
  for (const std::string& file : files) std::remove(file.c_str());
  char check[96];
  std::snprintf(check, sizeof check, "%ld rows; logging costs %.0f%% on top of W1 without logs",
                rows, 100 * (timing.ratio - 1));
  report("W4 logging every plant step", timing.first, timing.second, timing.ratio,
         static_cast<double>(summary.major_steps), check);
  return rows == 1000001 ? 0 : 1;
}

// W4's formatting alone (issue #20 §6): the numbers W4 logs, formatted as the CSV writer
// formats them (a column's value repeated from the row before is copied, not formatted),
// by double_to_chars and by fmt's shortest round trip ("{}", Dragonbox), in 15 turns: the
// ratio is fmt's time over double_to_chars', wall and CPU; steps_per_s is numbers per
// second. And how many of fmt's texts differ from double_to_chars' (std::to_chars').
int w4_format() {
  CompileOptions options;
  options.stop = "100";
  const BlockRegistry registry = builtin_registry();
  DiagramDefinition d =
      load_diagram_file(std::string(BLOCKFLOW_SOURCE_DIR) + "/diagrams/pid_lugre.xml");
  d.figures.clear();
  log_w4_signals(d);
  SignalTable table;
  Simulation(compile(d, registry, options)).run(&table);
  const std::size_t columns = table.names().size() + 1;
  std::vector<double> numbers;  // those the writer formats
  std::vector<std::uint64_t> last(columns, ~std::uint64_t{0});
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t c = 0; c < columns; ++c) {
      const double v = c == 0 ? table.times()[r] : table.at(r, static_cast<int>(c - 1));
      const auto bits = std::bit_cast<std::uint64_t>(v);
      if (std::isnan(v) || bits == last[c]) continue;
      last[c] = bits;
      numbers.push_back(v);
    }
  }
  std::vector<char> text(numbers.size() * 48 + 48, 0);  // touched: no page faults timed
  std::size_t ours_size = 0, fmt_size = 0;
  const auto with_fmt = [&] {
    char* end = text.data();
    for (double v : numbers) end = fmt::format_to(end, FMT_COMPILE("{}"), v);
    fmt_size = static_cast<std::size_t>(end - text.data());
  };
  const auto with_ours = [&] {
    char* end = text.data();
    for (double v : numbers) end = double_to_chars(end, v);
    ours_size = static_cast<std::size_t>(end - text.data());
  };
  // The thread's CPU time as well as the wall time: on a shared, loaded machine the wall
  // time counts the spells this thread waited for a core.
  std::vector<double> cpu_fmt, cpu_ours, cpu_ratios;
  const Comparison timing = compare(
      2 * kRepetitions + 1, [&] { cpu_fmt.push_back(thread_cpu_seconds_of(with_fmt)); },
      [&] {
        cpu_ours.push_back(thread_cpu_seconds_of(with_ours));
        cpu_ratios.push_back(cpu_fmt.back() / cpu_ours.back());
      });
  long differ = 0;
  std::string example;
  for (double v : numbers) {
    char ours[48], theirs[48];
    const std::string a(ours, double_to_chars(ours, v));
    const std::string b(theirs, fmt::format_to(theirs, FMT_COMPILE("{}"), v));
    if (a == b) continue;
    if (differ++ == 0) example = "; e.g. " + a + " as " + b;
  }
  char check[256];
  std::snprintf(check, sizeof check,
                "CPU time %.4f / %.4f s: ratio %.3f; %zu numbers (%zu and %zu bytes); %ld texts "
                "differ%s",
                median(cpu_fmt), median(cpu_ours), median(cpu_ratios), numbers.size(), fmt_size,
                ours_size, differ, example.c_str());
  report("W4 formatting: fmt {} / double_to_chars", timing.first, timing.second, timing.ratio,
         static_cast<double>(numbers.size()), check);
  return 0;
}

// The chain of N lags 1/(0.01 s + 1) driven by sin(pi t), rk4 at 1 ms for 10 s, end to end
// (parse, compile, run).
std::string lag_chain(int n) {
  std::string x =
      "<diagram name=\"lags\" format=\"1\"><simulation stop=\"10\" step=\"1e-3\"/>\n"
      "<block type=\"Sine\" name=\"u\" frequency=\"0.5\"/>\n";
  std::string previous = "u";
  for (int i = 0; i < n; ++i) {
    const std::string k = std::to_string(i);
    x += "<block type=\"Sum\" name=\"e" + k + "\" signs=\"+-\"/><block type=\"Gain\" name=\"g" + k +
         "\" gain=\"100\"/><block type=\"Integrator\" name=\"y" + k + "\"/>\n";
    x += "<connect from=\"" + previous + "\" to=\"e" + k + ".1\"/><connect from=\"y" + k +
         "\" to=\"e" + k + ".2\"/><connect from=\"e" + k + "\" to=\"g" + k +
         "\"/><connect from=\"g" + k + "\" to=\"y" + k + "\"/>\n";
    previous = "y" + k;
  }
  return x + "<log signal=\"" + previous + "\" name=\"y\" every=\"0.1\"/></diagram>\n";
}

int lags(int n) {
  const std::string xml = lag_chain(n);
  std::string csv;
  const double seconds =
      median_seconds(kRepetitions, [&] { csv = run_to_memory(compile_text(xml)); });
  // y at t = 9.9 s: hit times are k/10, written as 9.9.
  const std::size_t at = csv.find("\n9.9,");
  const double y = at == std::string::npos ? NAN : std::strtod(csv.c_str() + at + 5, nullptr);
  char check[64];
  std::snprintf(check, sizeof check, "y(9.9) = %.6f", y);
  report("lag chain N=" + std::to_string(n) + " (end to end)", seconds, 0, 0, 10000.0 * (3 * n + 1),
         check);
  const double expected = n == 1000 ? 0.200818 : n == 100 ? 0.293210 : y;
  return std::abs(y - expected) < 5e-7 ? 0 : 1;
}

// The same chain as a file, for `blockflow validate` timed as a whole process (issue 20
// §5: 100 000 lags are 300 001 blocks in about 30 MB).
int write_lags(int n, const char* path) {
  std::FILE* out = std::fopen(path, "wb");
  if (out == nullptr) return 1;
  const std::string xml = lag_chain(n);
  const bool written = std::fwrite(xml.data(), 1, xml.size(), out) == xml.size();
  return std::fclose(out) == 0 && written ? 0 : 1;
}

// W3: N blocks as a chain of (Gain, Sum, UnitDelay, Integrator) units, or a fan-out of
// about N gains summed back into one signal; 1000 rk4 steps of 1 ms.
std::string scale_diagram(const std::string& shape, int n) {
  std::string x =
      "<diagram name=\"scale\" format=\"1\"><simulation stop=\"1\" step=\"1e-3\"/>\n"
      "<block type=\"Sine\" name=\"u\"/>\n";
  if (shape == "chain") {
    std::string previous = "u";
    for (int i = 0; i < n / 4; ++i) {
      const std::string k = std::to_string(i);
      x += "<block type=\"Gain\" name=\"g" + k + "\" gain=\"0.9\"/><block type=\"Sum\" name=\"s" +
           k + "\" signs=\"+-\"/><block type=\"UnitDelay\" name=\"d" + k +
           "\" sample_time=\"1e-3\"/><block type=\"Integrator\" name=\"x" + k + "\"/>\n";
      x += "<connect from=\"" + previous + "\" to=\"g" + k + "\"/><connect from=\"g" + k +
           "\" to=\"s" + k + ".1\"/><connect from=\"d" + k + "\" to=\"s" + k +
           ".2\"/><connect from=\"s" + k + "\" to=\"d" + k + "\"/><connect from=\"s" + k +
           "\" to=\"x" + k + "\"/>\n";
      previous = "x" + k;
    }
    return x + "<log signal=\"" + previous + "\" name=\"y\" every=\"0.5\"/></diagram>\n";
  }
  // u -> gains -> partial sums of kGroup gains each -> one sum -> integrator: the sums'
  // inputs stay well under the cap on ports per block.
  constexpr int kGroup = 256;
  const int groups = std::max(1, (n - 3) / (kGroup + 1));
  const int fan = std::max(1, n - 3 - groups);
  x += "<block type=\"Sum\" name=\"all\" signs=\"" + std::string(groups, '+') +
       "\"/><block type=\"Integrator\" name=\"x\"/><connect from=\"all\" to=\"x\"/>\n";
  std::vector<int> group_size(groups, 0);
  for (int i = 0; i < fan; ++i) ++group_size[i * groups / fan];
  for (int g = 0; g < groups; ++g) {
    x += "<block type=\"Sum\" name=\"p" + std::to_string(g) + "\" signs=\"" +
         std::string(group_size[g], '+') + "\"/><connect from=\"p" + std::to_string(g) +
         "\" to=\"all." + std::to_string(g + 1) + "\"/>\n";
  }
  std::vector<int> filled(groups, 0);
  for (int i = 0; i < fan; ++i) {
    const std::string k = std::to_string(i);
    const int g = i * groups / fan;  // neighbours share a sum, as a person would draw it
    x += "<block type=\"Gain\" name=\"g" + k + "\" gain=\"" + std::to_string(1.0 / fan) +
         "\"/><connect from=\"u\" to=\"g" + k + "\"/><connect from=\"g" + k + "\" to=\"p" +
         std::to_string(g) + "." + std::to_string(++filled[g]) + "\"/>\n";
  }
  return x + "<log signal=\"x\" name=\"y\" every=\"0.5\"/></diagram>\n";
}

// `whole`: rk4 integrates the model whole, not in parts (SimulationOptions), to show what
// the parts save.
int scale(const std::string& shape, int n, bool whole) {
  const std::string xml = scale_diagram(shape, n);
  // Parse and compile; the model of the last repetition is destroyed outside the timer.
  CompiledModel model;
  std::vector<double> compile_times;
  for (int i = 0; i < 3; ++i) {
    CompiledModel fresh;
    compile_times.push_back(seconds_of([&] { fresh = compile_text(xml); }));
    model = std::move(fresh);
  }
  const double compile_seconds = median(compile_times);
  std::string csv;
  SimulationOptions options;
  if (whole) options.calls_per_part = 0;
  const auto run = [&] { csv = run_to_memory(model, nullptr, options); };
  // At least 5 runs, and for a small N enough of them to fill a quarter of a second: its
  // time per block-step is the denominator of the scaling ratio, and a run of a millisecond
  // alone would make that ratio a measure of the machine's noise.
  const double first = seconds_of(run);
  const int repetitions = std::clamp(static_cast<int>(std::ceil(0.25 / first)), 5, 201);
  const double run_seconds = median_seconds(repetitions, run);
  const double per_block_step = run_seconds / (static_cast<double>(model.blocks.size()) * 1000);
  char check[128];
  std::snprintf(check, sizeof check, "%zu blocks; compile %.3f s; %.1f ns per block-step",
                model.blocks.size(), compile_seconds, per_block_step * 1e9);
  report("W3 " + shape + " N=" + std::to_string(n) + (whole ? " integrated whole" : ""),
         run_seconds, 0, 0, static_cast<double>(model.blocks.size()) * 1000, check);
  return 0;
}

// W3's target: time per block-step at N = `large` over that at N = `small`, the two run in
// turns (the small one repeated to take about as long), so that a slow spell of the shared
// machine falls on both; the median of the pairs' ratios. The check: both runs' CSVs are
// those of their first run.
int scale_ratio(const std::string& shape, int small, int large) {
  const CompiledModel a = compile_text(scale_diagram(shape, small));
  const CompiledModel b = compile_text(scale_diagram(shape, large));
  const std::string csv_a = run_to_memory(a), csv_b = run_to_memory(b);
  const double once_a = seconds_of([&] { run_to_memory(a); });
  const double once_b = seconds_of([&] { run_to_memory(b); });
  const int repeats = std::max(1, static_cast<int>(std::lround(once_b / once_a)));
  bool same = true;
  const Comparison timing = compare(
      5,
      [&] {
        for (int i = 0; i < repeats; ++i) same &= run_to_memory(a) == csv_a;
      },
      [&] { same &= run_to_memory(b) == csv_b; });
  const double per_a = timing.first / repeats / (static_cast<double>(a.blocks.size()) * 1000);
  const double per_b = timing.second / (static_cast<double>(b.blocks.size()) * 1000);
  char check[160];
  std::snprintf(check, sizeof check, "in turns: %.1f and %.1f ns per block-step%s", per_a * 1e9,
                per_b * 1e9, same ? "" : "; a CSV CHANGED between runs");
  report("W3 " + shape + " per block-step N=" + std::to_string(large) +
             " / N=" + std::to_string(small),
         timing.second, 0,
         repeats * static_cast<double>(a.blocks.size()) /
             (timing.ratio * static_cast<double>(b.blocks.size())),
         static_cast<double>(b.blocks.size()) * 1000, check);
  return same ? 0 : 1;
}

// N instances of the file subsystem tests/data/hierarchy/lag.xml, each with its own tau,
// driven by one sine: parse, flatten and compile.
CompiledModel subsystem_array(int n, const BlockRegistry& registry) {
  std::string xml = "<diagram name=\"array\" format=\"1\">\n<block type=\"Sine\" name=\"s\"/>\n";
  for (int i = 0; i < n; ++i) {
    const std::string name = "lag" + std::to_string(i);
    xml += "<subsystem name=\"" + name + "\" file=\"lag.xml\"><set name=\"tau\" value=\"" +
           std::to_string(0.1 + i * 1e-3) + "\"/></subsystem>\n<connect from=\"s\" to=\"" + name +
           ".u\"/>\n";
  }
  xml += "<log signal=\"lag" + std::to_string(n - 1) + ".y\" name=\"y\"/></diagram>\n";
  // Beside the subsystem's file, so that file="lag.xml" resolves.
  const std::string path =
      std::string(BLOCKFLOW_SOURCE_DIR) + "/tests/data/hierarchy/generated.xml";
  return compile(load_diagram_text(xml, path), registry);
}

int subsystems(int n) {
  const BlockRegistry registry = builtin_registry();
  CompiledModel model;
  const double seconds =
      median_seconds(kRepetitions, [&] { model = subsystem_array(n, registry); });
  // The check: n copies of one instance's blocks and state, beside the sine.
  const CompiledModel one = subsystem_array(1, registry);
  const std::size_t blocks = model.blocks.size();
  const bool right = blocks == 1 + n * (one.blocks.size() - 1) &&
                     model.continuous_state_size == n * one.continuous_state_size;
  char check[128];
  std::snprintf(check, sizeof check, "%zu blocks; %d states%s (steps_per_s: blocks per s)", blocks,
                model.continuous_state_size, right ? "" : "; NOT n copies of one instance");
  report("subsystem array N=" + std::to_string(n) + " (load and compile)", seconds, 0, 0,
         static_cast<double>(blocks), check);
  return right ? 0 : 1;
}

// ODE: a nonlinear system of 20 states and 60 terms, x_i' = -a_i x_i + b_i x_(i-1) +
// c_i x_i x_(i+1) (indices cyclic), written as one ODE block's equations against the same
// system hand-wired from Integrator, Gain, Product and Sum blocks (120 blocks): rk4, the
// same steps. The check: both give the same logged states.
std::string ode_system_diagram(bool as_equations) {
  constexpr int n = 20;
  const auto coefficient = [](double base, double step, int i) {
    return number_text(base + step * i);
  };
  const auto state = [](int i) {
    std::string name = "x";  // appended: g++ 12 warns, wrongly, on "x" + std::to_string(i)
    name += std::to_string((i + n) % n + 1);
    return name;
  };
  std::string xml =
      "<diagram name=\"ode\" format=\"1\">\n"
      "<simulation stop=\"20\" step=\"0.001\" solver=\"rk4\"/>\n";
  if (as_equations) {
    std::string derivatives, initial;
    for (int i = 0; i < n; ++i) {
      if (i > 0) {
        derivatives += "; ";
        initial += ", ";
      }
      derivatives += "-" + coefficient(1, 0.05, i) + "*" + state(i) + " + " +
                     coefficient(0.5, 0.01, i) + "*" + state(i - 1) + " + " +
                     coefficient(0.01, 0.002, i) + "*" + state(i) + "*" + state(i + 1);
      initial += coefficient(1, 0.1, i);
    }
    xml += "<block type=\"ODE\" name=\"x\" states=\"20\" initial=\"" + initial +
           "\" derivatives=\"" + derivatives + "\"/>\n<log signal=\"x\" every=\"0.1\"/>\n";
    return xml + "</diagram>\n";
  }
  for (int i = 0; i < n; ++i) {
    const std::string x = state(i), k = std::to_string(i + 1);
    xml += "<block type=\"Integrator\" name=\"" + x + "\" initial=\"" + coefficient(1, 0.1, i) +
           "\"/>\n<block type=\"Gain\" name=\"a" + k + "\" gain=\"-" + coefficient(1, 0.05, i) +
           "\"/>\n<block type=\"Gain\" name=\"b" + k + "\" gain=\"" + coefficient(0.5, 0.01, i) +
           "\"/>\n<block type=\"Product\" name=\"p" + k + "\"/>\n<block type=\"Gain\" name=\"c" +
           k + "\" gain=\"" + coefficient(0.01, 0.002, i) + "\"/>\n<block type=\"Sum\" name=\"d" +
           k + "\" signs=\"+++\"/>\n";
    xml += "<connect from=\"" + x + "\" to=\"a" + k + "\"/><connect from=\"" + state(i - 1) +
           "\" to=\"b" + k + "\"/><connect from=\"" + x + "\" to=\"p" + k +
           ".1\"/><connect from=\"" + state(i + 1) + "\" to=\"p" + k + ".2\"/><connect from=\"p" +
           k + "\" to=\"c" + k + "\"/>\n<connect from=\"a" + k + "\" to=\"d" + k +
           ".1\"/><connect from=\"b" + k + "\" to=\"d" + k + ".2\"/><connect from=\"c" + k +
           "\" to=\"d" + k + ".3\"/><connect from=\"d" + k + "\" to=\"" + x + "\"/>\n";
  }
  for (int i = 0; i < n; ++i) xml += "<log signal=\"" + state(i) + "\" every=\"0.1\"/>\n";
  return xml + "</diagram>\n";
}

int ode_against_hand_wired() {
  const CompiledModel equations = compile_text(ode_system_diagram(true));
  const CompiledModel wired = compile_text(ode_system_diagram(false));
  SignalTable a, b;
  RunSummary summary;
  const Comparison timing = compare(
      kRepetitions,
      [&] {
        a = SignalTable();
        Simulation simulation(equations);
        summary = simulation.run(&a);
      },
      [&] {
        b = SignalTable();
        Simulation simulation(wired);
        simulation.run(&b);
      });
  double worst = 0;
  bool same_shape = a.rows() == b.rows() && a.rows() > 0;
  for (int i = 0; same_shape && i < 20; ++i) {
    std::string element = "x[", state = "x";
    element += std::to_string(i);
    element += "]";
    state += std::to_string(i + 1);
    const int ca = a.find(element), cb = b.find(state);
    same_shape = ca >= 0 && cb >= 0;
    for (std::size_t r = 0; same_shape && r < a.rows(); ++r) {
      worst = std::max(worst, std::abs(a.at(r, ca) - b.at(r, cb)));
    }
  }
  char check[160];
  std::snprintf(check, sizeof check,
                "max|x_ode - x_wired| %.1e over %zu rows (twin_s: the hand-wired %zu blocks)",
                worst, a.rows(), wired.blocks.size());
  report("ODE 20 states 60 terms vs hand-wired (rk4 20000 steps)", timing.first, timing.second,
         timing.ratio, static_cast<double>(summary.major_steps), check);
  return same_shape && worst <= 1e-12 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "w1") return paper("W1 fixed PID 100 s", "/diagrams/pid_lugre.xml", twins::fixed_pid);
  // W1 against the twin whose plant passes its signals through memory as the engine does:
  // the engine's cost beyond that of a signal buffer (its calls, Contexts and bookkeeping).
  if (what == "w1-floor") {
    return paper("W1 against its twin through memory", "/diagrams/pid_lugre.xml",
                 twins::fixed_pid_through_memory, "the twin through memory");
  }
  if (what == "w2") return paper("W2 RBF-PID 100 s", "/diagrams/rbf_pid_lugre.xml", twins::rbf_pid);
  if (what == "w4") return logging();
  if (what == "w4-format") return w4_format();
  if (what == "lags" && argc > 2) return lags(std::atoi(argv[2]));
  if (what == "write-lags" && argc > 3) return write_lags(std::atoi(argv[2]), argv[3]);
  if (what == "scale" && argc > 3) {
    return scale(argv[2], std::atoi(argv[3]), argc > 4 && std::string(argv[4]) == "whole");
  }
  if (what == "subsystems" && argc > 2) return subsystems(std::atoi(argv[2]));
  if (what == "ode") return ode_against_hand_wired();
  if (what == "scale-ratio" && argc > 4) {
    return scale_ratio(argv[2], std::atoi(argv[3]), std::atoi(argv[4]));
  }
  std::fprintf(stderr,
               "usage: engine_bench w1|w1-floor|w2|w4|w4-format|lags N|write-lags N FILE|"
               "scale chain|fan N [whole]|scale-ratio chain|fan N1 N2|subsystems N|ode\n");
  return 2;
}
