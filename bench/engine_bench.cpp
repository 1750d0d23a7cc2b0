// The engine against hand-written C++ (issue: performance). One workload per process, so
// that the peak RSS printed is the workload's own:
//   engine_bench w1 | w2 | w4 | lags N | scale chain|fan N
// Each prints one CSV line: workload,engine_s,twin_s,ratio,steps_per_s,peak_rss_mib,check
// Times are medians of 5 repetitions; "check" is the agreement the run was checked to.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "blockflow/compiler.h"
#include "blockflow/diagram.h"
#include "blockflow/simulator.h"
#include "library.h"
#include "paper_twins.h"

using namespace blockflow;

namespace {

using Clock = std::chrono::steady_clock;

double median_seconds(int repetitions, const std::function<void()>& work) {
  std::vector<double> times;
  for (int i = 0; i < repetitions; ++i) {
    const auto began = Clock::now();
    work();
    times.push_back(std::chrono::duration<double>(Clock::now() - began).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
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
std::string run_to_memory(const CompiledModel& model, RunSummary* summary = nullptr) {
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* memory = open_memstream(&buffer, &size);
  {
    CsvWriter csv(memory);
    Simulation simulation(model);
    const RunSummary s = simulation.run(&csv);
    if (summary) *summary = s;
  }
  std::fclose(memory);
  std::string text(buffer, size);
  std::free(buffer);
  return text;
}

// max |column| of a CSV, over its rows with a value.
double max_abs(const std::string& csv, const std::string& column) {
  std::size_t end = csv.find('\n');
  std::vector<std::string> header;
  for (std::size_t b = 0, e; b < end; b = e + 1) {
    e = std::min(csv.find(',', b), end);
    header.push_back(csv.substr(b, e - b));
  }
  const std::size_t c = std::find(header.begin(), header.end(), column) - header.begin();
  double worst = 0;
  for (std::size_t line = end + 1; line < csv.size();) {
    const std::size_t next = csv.find('\n', line);
    std::size_t b = line;
    for (std::size_t k = 0; k < c; ++k) b = csv.find(',', b) + 1;
    const std::size_t e = std::min(csv.find(',', b), next);
    if (e > b) worst = std::max(worst, std::abs(std::strtod(csv.c_str() + b, nullptr)));
    line = next + 1;
  }
  return worst;
}

void report(const std::string& workload, double engine, double twin, double steps,
            const std::string& check) {
  std::printf("%s,%.4f,%s,%s,%.4g,%.1f,%s\n", workload.c_str(), engine,
              twin > 0 ? std::to_string(twin).c_str() : "",
              twin > 0 ? std::to_string(engine / twin).c_str() : "", steps / engine, peak_rss_mib(),
              check.c_str());
}

// W1 / W2: a paper diagram over 100 s against its twin; both must give the same max |e|.
int paper(const std::string& workload, const std::string& diagram, bool rbf) {
  CompileOptions options;
  options.stop = "100";
  const CompiledModel model = compile_file(std::string(BLOCKFLOW_SOURCE_DIR) + diagram, options);
  twins::Experiment x;
  x.stop = 100;
  std::string csv;
  std::vector<twins::Sample> twin;
  RunSummary summary;
  const double engine = median_seconds(5, [&] { csv = run_to_memory(model, &summary); });
  const double hand =
      median_seconds(5, [&] { twin = rbf ? twins::rbf_pid(x) : twins::fixed_pid(x); });
  double twin_max = 0;
  for (const twins::Sample& s : twin) twin_max = std::max(twin_max, std::abs(s.e));
  const double engine_max = max_abs(csv, "e");
  const double difference = std::abs(engine_max - twin_max);
  char check[96];
  std::snprintf(check, sizeof check, "max|e| %.12f vs twin: diff %.1e", engine_max, difference);
  report(workload, engine, hand, static_cast<double>(summary.major_steps), check);
  return difference <= 1e-12 ? 0 : 1;
}

// W4: W1 logging theta, omega, u and e at every plant step (1 000 000 rows) to a file.
int logging() {
  CompileOptions options;
  options.stop = "100";
  std::string path = std::string(BLOCKFLOW_SOURCE_DIR) + "/diagrams/pid_lugre.xml";
  const BlockRegistry registry = builtin_registry();
  DiagramDefinition d = load_diagram_file(path);
  const CompiledModel quiet = compile(d, registry, options);
  d.logs = {{"plant.theta", "theta", "", d.where},
            {"plant.omega", "omega", "", d.where},
            {"u", "u", "", d.where},
            {"e", "e", "", d.where}};
  const CompiledModel logged = compile(d, registry, options);
  RunSummary summary;
  const double without = median_seconds(5, [&] {
    Simulation s(quiet);
    summary = s.run(nullptr);
  });
  const char* out = "/tmp/blockflow_bench_w4.csv";
  long rows = 0;
  const double with = median_seconds(5, [&] {
    std::FILE* f = std::fopen(out, "w");
    {
      CsvWriter csv(f);
      Simulation s(logged);
      rows = s.run(&csv).rows;
    }
    std::fclose(f);
  });
  std::remove(out);
  char check[96];
  std::snprintf(check, sizeof check, "%ld rows; logging costs %.0f%% on top of W1 without logs",
                rows, 100 * (with / without - 1));
  report("W4 logging every plant step", with, without, static_cast<double>(summary.major_steps),
         check);
  return rows == 1000001 ? 0 : 1;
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
  const double seconds = median_seconds(5, [&] { csv = run_to_memory(compile_text(xml)); });
  // y at t = 9.9 s: hit times are k/10, written as 9.9.
  const std::size_t at = csv.find("\n9.9,");
  const double y = at == std::string::npos ? NAN : std::strtod(csv.c_str() + at + 5, nullptr);
  char check[64];
  std::snprintf(check, sizeof check, "y(9.9) = %.6f", y);
  report("lag chain N=" + std::to_string(n) + " (end to end)", seconds, 0, 10000.0 * (3 * n + 1),
         check);
  const double expected = n == 1000 ? 0.200818 : n == 100 ? 0.293210 : y;
  return std::abs(y - expected) < 5e-7 ? 0 : 1;
}

// W3: N blocks as a chain of (Gain, Sum, UnitDelay, Integrator) units, or a fan-out of N
// gains into one N-input Sum; 1000 rk4 steps of 1 ms.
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
  const int fan = std::max(1, n - 3);
  x += "<block type=\"Sum\" name=\"all\" signs=\"" + std::string(fan, '+') +
       "\"/><block type=\"Integrator\" name=\"x\"/><connect from=\"all\" to=\"x\"/>\n";
  for (int i = 0; i < fan; ++i) {
    const std::string k = std::to_string(i);
    x += "<block type=\"Gain\" name=\"g" + k + "\" gain=\"" + std::to_string(1.0 / fan) +
         "\"/><connect from=\"u\" to=\"g" + k + "\"/><connect from=\"g" + k + "\" to=\"all." +
         std::to_string(i + 1) + "\"/>\n";
  }
  return x + "<log signal=\"x\" name=\"y\" every=\"0.5\"/></diagram>\n";
}

int scale(const std::string& shape, int n) {
  const std::string xml = scale_diagram(shape, n);
  CompiledModel model;
  const double compile_seconds = median_seconds(3, [&] { model = compile_text(xml); });
  std::string csv;
  const double run_seconds = median_seconds(3, [&] { csv = run_to_memory(model); });
  const double per_block_step = run_seconds / (static_cast<double>(model.blocks.size()) * 1000);
  char check[128];
  std::snprintf(check, sizeof check, "%zu blocks; compile %.3f s; %.1f ns per block-step",
                model.blocks.size(), compile_seconds, per_block_step * 1e9);
  report("W3 " + shape + " N=" + std::to_string(n), run_seconds, 0,
         static_cast<double>(model.blocks.size()) * 1000, check);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "w1") return paper("W1 fixed PID 100 s", "/diagrams/pid_lugre.xml", false);
  if (what == "w2") return paper("W2 RBF-PID 100 s", "/diagrams/rbf_pid_lugre.xml", true);
  if (what == "w4") return logging();
  if (what == "lags" && argc > 2) return lags(std::atoi(argv[2]));
  if (what == "scale" && argc > 3) return scale(argv[2], std::atoi(argv[3]));
  std::fprintf(stderr, "usage: engine_bench w1|w2|w4|lags N|scale chain|fan N\n");
  return 2;
}
