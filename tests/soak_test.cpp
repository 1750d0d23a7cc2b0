// Soak: 10^7 major steps of the Figure 1 diagram (RBF-PID on the LuGre servo, every signal
// logged to /dev/null) must not grow in memory: the RSS at the end is within 1 MiB of the
// RSS after the first 10^5 steps. Labelled "soak": not in the default ctest run.
// Usage: soak_test DIAGRAM [MAJOR_STEPS]
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "blockflow/compiler.h"
#include "blockflow/csv_writer.h"
#include "blockflow/diagram.h"
#include "blockflow/simulator.h"
#include "library.h"

namespace {

long rss_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: soak_test DIAGRAM [MAJOR_STEPS]\n");
    return 2;
  }
  const double steps = argc > 2 ? std::atof(argv[2]) : 1e7;
  const blockflow::BlockRegistry registry = blockflow::builtin_registry();
  blockflow::CompileOptions options;
  // Major steps come at the plant's step (0.1 ms in the paper's diagram).
  const blockflow::CompiledModel probe =
      blockflow::compile(blockflow::load_diagram_file(argv[1]), registry, options);
  options.stop = std::to_string(probe.start_time + steps * probe.step);
  const blockflow::CompiledModel model =
      blockflow::compile(blockflow::load_diagram_file(argv[1]), registry, options);

  std::FILE* sink = std::fopen("/dev/null", "w");
  blockflow::CsvWriter csv(sink);
  blockflow::Simulation simulation(model);
  long early = -1;
  long peak_between = 0;
  const auto progress = [&](double t) {
    const double done = (t - model.start_time) / model.step;
    if (early < 0 && done >= 1e5) early = rss_kib();
    if (early >= 0) peak_between = std::max(peak_between, rss_kib());
  };
  const blockflow::RunSummary summary = simulation.run(&csv, progress);
  csv.flush();
  std::fclose(sink);
  const long end = rss_kib();
  std::printf(
      "%ld major steps, %ld rows; RSS after 1e5 steps %ld KiB, at the end %ld KiB "
      "(largest in between %ld KiB)\n",
      summary.major_steps, summary.rows, early, end, peak_between);
  if (summary.major_steps < static_cast<long>(steps) || early < 0) {
    std::printf("FAILED: the run was shorter than asked\n");
    return 1;
  }
  if (end - early > 1024) {
    std::printf("FAILED: memory grew by %ld KiB\n", end - early);
    return 1;
  }
  return 0;
}
