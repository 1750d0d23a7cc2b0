// One diagram under one solver, timed in this process: the blockflow side of the
// work-precision table that bench/work_precision.py prints (the SciPy side is timed there).
// Usage: ivp_bench DIAGRAM SOLVER RTOL ATOL
// Prints one line: steps,rejected,evaluations,jacobians,seconds,LAST_ROW with the run's
// solver counts, the median wall time of its runs (3 at least, more until 0.3 s have passed;
// compiled once, the rows kept in memory) and the last logged row's values (%.17g, spaces).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <vector>

#include "blockflow/compiler.h"
#include "blockflow/diagram.h"
#include "blockflow/simulator.h"
#include "library.h"

using namespace blockflow;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: ivp_bench DIAGRAM SOLVER RTOL ATOL\n");
    return 2;
  }
  try {
    CompileOptions options;
    options.solver = argv[2];
    options.rtol = argv[3];
    options.atol = argv[4];
    const BlockRegistry registry = builtin_registry();
    const CompiledModel model = compile(load_diagram_file(argv[1]), registry, options);
    std::vector<double> seconds;
    RunSummary summary;
    SignalTable table;
    double total = 0;
    while (seconds.size() < 3 || (total < 0.3 && seconds.size() < 101)) {
      table = SignalTable();
      const auto began = std::chrono::steady_clock::now();
      summary = Simulation(model).run(&table);
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
      total += seconds.back();
    }
    std::sort(seconds.begin(), seconds.end());
    const SolverStats& s = summary.solver;
    std::printf("%ld,%ld,%ld,%ld,%.6g,", s.accepted, s.rejected, s.evaluations, s.jacobians,
                seconds[seconds.size() / 2]);
    for (std::size_t c = 0; c < table.names().size(); ++c) {
      std::printf("%s%.17g", c > 0 ? " " : "", table.at(table.rows() - 1, static_cast<int>(c)));
    }
    std::printf("\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
