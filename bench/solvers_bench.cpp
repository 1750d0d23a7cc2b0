// Solvers on the paper's servo (diagrams/examples/servo_reversals.xml): the LuGre plant
// driven open-loop by a torque that reverses it 20 times in 2 s. For each error-controlled solver
// at rtol 1e-6: its steps, derivative evaluations, wall time and error against a tight reference,
// next to rk4 at the largest step (from a ladder) that is at least as accurate. Wall times: median
// of 5 runs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "blockflow/compiler.h"
#include "blockflow/csv_writer.h"
#include "blockflow/diagram.h"
#include "blockflow/simulator.h"
#include "library.h"

using namespace blockflow;

namespace {

struct Result {
  RunSummary summary;
  std::vector<double> theta;  // at t = k ms
  double seconds = 0;
};

Result run(const CompileOptions& options) {
  const BlockRegistry registry = builtin_registry();
  const CompiledModel model = compile(load_diagram_file(std::string(BLOCKFLOW_SOURCE_DIR) +
                                                        "/diagrams/examples/servo_reversals.xml"),
                                      registry, options);
  Result result;
  std::vector<double> times;
  for (int repetition = 0; repetition < 5; ++repetition) {
    char* buffer = nullptr;
    std::size_t size = 0;
    std::FILE* memory = open_memstream(&buffer, &size);
    const auto began = std::chrono::steady_clock::now();
    {
      CsvWriter csv(memory);
      Simulation simulation(model);
      result.summary = simulation.run(&csv);
    }
    times.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
    std::fclose(memory);
    if (repetition == 0) {
      std::string text(buffer, size);
      std::size_t line = text.find('\n') + 1;
      while (line < text.size()) {
        const std::size_t comma = text.find(',', line), end = text.find('\n', line);
        result.theta.push_back(std::stod(text.substr(comma + 1, end - comma - 1)));
        line = end + 1;
      }
    }
    std::free(buffer);
  }
  std::sort(times.begin(), times.end());
  result.seconds = times[2];
  return result;
}

double max_error(const Result& a, const Result& reference) {
  double worst = 0;
  for (std::size_t i = 0; i < a.theta.size(); ++i) {
    worst = std::max(worst, std::abs(a.theta[i] - reference.theta[i]));
  }
  return worst;
}

CompileOptions with(const std::string& solver, const std::string& rtol, const std::string& step) {
  CompileOptions o;
  o.solver = solver;
  if (!rtol.empty()) {
    o.rtol = rtol;
    o.atol = "1e-3*" + rtol;
  }
  if (!step.empty()) o.step = step;
  return o;
}

void print(const char* label, const Result& r, double error) {
  std::printf("%-28s %9ld %9ld %12ld %11.2e %10.2f\n", label, r.summary.solver.accepted,
              r.summary.solver.rejected, r.summary.solver.evaluations, error, r.seconds * 1e3);
}

}  // namespace

int main() {
  const Result reference = run(with("dopri5", "1e-12", ""));
  std::printf(
      "LuGre servo, 2 s, 20 velocity reversals; error = max |theta - reference| at the "
      "1 ms log points\n(reference: dopri5 at rtol 1e-12, atol 1e-15); rtol 1e-6 with "
      "atol 1e-9; time: median of 5 runs\n\n");
  struct Rung {
    const char* step;
    Result result;
    double error;
  };
  std::vector<Rung> ladder;
  for (const char* step :
       {"1e-3", "5e-4", "4e-4", "3e-4", "2e-4", "1e-4", "5e-5", "2e-5", "1e-5"}) {
    Result r = run(with("rk4", "", step));
    const double error = max_error(r, reference);
    ladder.push_back({step, std::move(r), error});
  }
  std::printf("%-28s %9s %9s %12s %11s %10s\n", "solver", "steps", "rejected", "evaluations",
              "error [rad]", "time [ms]");
  for (const char* solver : {"dopri5", "bs23", "rosenbrock23"}) {
    const Result r = run(with(solver, "1e-6", ""));
    const double error = max_error(r, reference);
    print((std::string(solver) + " rtol 1e-6").c_str(), r, error);
    // rk4 at the largest step of the ladder that is at least as accurate.
    for (const Rung& rung : ladder) {
      if (rung.error <= error) {
        print((std::string("  rk4 as accurate: h = ") + rung.step).c_str(), rung.result,
              rung.error);
        break;
      }
    }
  }
  std::printf("\nrk4 alone (no zero-crossing location: the kinks at v = 0 cost it its order):\n");
  for (const Rung& rung : ladder) {
    print((std::string("rk4 h = ") + rung.step).c_str(), rung.result, rung.error);
  }
  return 0;
}
