// Runs a compiled model. Each major step, like Simulink:
//
//   t = start
//   loop:
//     outputs of every block due at t, in execution order   (continuous ones always)
//     check every signal is finite                           (else SimulationError)
//     log the columns due at t
//     discrete updates of the blocks hit at t
//     if t == stop: done
//     t_next = min(next hit of any rate, next solver grid point, stop)
//     integrate the continuous states from t to t_next      (minor steps: continuous
//     t = t_next                                              blocks' outputs only)
//
// Hit times and grid points are computed from integers (k * period + offset), never
// accumulated. All run-time state lives here; the model is only read.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "blockflow/csv_writer.h"
#include "blockflow/model.h"
#include "blockflow/solver.h"

namespace blockflow {

struct RunSummary {
  double end_time = 0;
  long major_steps = 0;
  long rows = 0;
  long evaluations = 0;  // derivative evaluations by the solver
};

class Simulation {
 public:
  explicit Simulation(const CompiledModel& model);
  ~Simulation();

  // Called about every few thousand major steps with the current time.
  using Progress = std::function<void(double time)>;

  // Runs from the model's start to its stop time, writing the logged rows to `csv` (may be
  // null). On a non-finite signal it throws SimulationError after writing the rows so far.
  RunSummary run(CsvWriter* csv, const Progress& progress = {});

  // The signal buffer after the last computed outputs (for tests and tools).
  const std::vector<double>& signals() const { return signals_; }

 private:
  class Continuous;

  Context context(int block, double t, double* x, double* dx);
  void compute_outputs(const std::vector<int>& blocks, double t);
  void check_finite(double t) const;
  void write_row(CsvWriter& csv, double t);

  const CompiledModel& model_;
  std::vector<double> signals_;
  std::vector<double> continuous_state_;
  std::vector<double> discrete_state_;
  std::vector<char> hit_;                    // per rate: hit at the current major step
  std::vector<Context::Pointers> pointers_;  // per block: where its ports and states live
  std::vector<int> rate_;                    // per block
  std::unique_ptr<Solver> solver_;
  std::unique_ptr<Continuous> continuous_;
};

}  // namespace blockflow
