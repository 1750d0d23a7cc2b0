// Runs a compiled model. Each major step, like Simulink:
//
//   t = start
//   loop:
//     outputs of every block due at t, in execution order   (continuous ones always)
//     check every signal is finite                           (else SimulationError)
//     log the columns due at t
//     discrete updates of the blocks hit at t
//     if t == stop: done
//     fixed-step solver:
//       t_next = min(next hit of any rate, next solver grid point, stop)
//       integrate the continuous states from t to t_next    (minor steps: continuous
//                                                             blocks' outputs only)
//     error-controlled solver:
//       t_limit = min(next hit of a block's rate, stop)
//       one accepted step of at most t_limit - t            (its own step size)
//       if a zero-crossing function changed sign: find where on the dense output and
//         end the step there, so the next major step switches the block's mode
//       log the rows of `every` logs that fall inside the step, from the dense output
//     t = t_next
//
// Hit times and grid points are computed from integers (k * period + offset), never
// accumulated. All run-time state lives here; the model is only read.
#pragma once

#include <atomic>
#include <cstdint>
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
  SolverStats solver;       // steps, evaluations, Jacobians, factorisations
  long zero_crossings = 0;  // located and stepped to
};

class Simulation {
 public:
  explicit Simulation(const CompiledModel& model);
  ~Simulation();

  // Called about every few thousand major steps with the current time.
  using Progress = std::function<void(double time)>;

  // Runs from the model's start to its stop time, writing the logged rows to `csv` (may be
  // null). On a non-finite signal, a solver failure or an exception from a block's code it
  // throws SimulationError (naming the block) after writing the rows so far.
  RunSummary run(CsvWriter* csv, const Progress& progress = {});

  // Makes run() stop at its next major step with SimulationStopped, the rows so far written.
  // Async-signal-safe: a signal handler may call it while run() is running.
  void request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }

 private:
  class Continuous;

  // Every call of a block's code goes through here, so a fault can name the block.
  Context context(int block, double t, double* x, double* dx, bool major = true) {
    calling_block_ = block;
    calling_time_ = t;
    return Context(slots_[block], t, x, dx, major, !major && hold_mode_);
  }
  RunSummary run_steps(CsvWriter* csv, const Progress& progress);
  void compute_outputs(const std::vector<int>& blocks, double t);
  // Every signal, or (between hits) the continuous blocks' outputs only.
  void check_finite(double t, bool everything) const;
  void write_row(CsvWriter& csv, double t);
  // Continuous blocks' outputs at a stage (t, x), holding their modes.
  void minor_outputs(double t, double* x);
  void evaluate_crossings(double t, double* x, std::vector<double>& g);
  // Error-controlled integration from t to at most t_limit; returns the time reached.
  double integrate_adaptive(double t, double t_limit, CsvWriter* csv, RunSummary& summary);
  // The fraction of the step (t, h) just past the earliest crossing in (0, hi]; the
  // crossing functions at hi are in crossings_end_.
  double locate_crossing(double t, double h, double hi);
  void watch_stage(double t, double* x);
  static bool sign_changed(double a, double b);
  void log_inside_step(double t0, double h, double t1, CsvWriter& csv);
  [[noreturn]] void solver_failed(const SolverFailure& failure, double t) const;

  const CompiledModel& model_;
  std::vector<double> signals_;
  std::vector<double> continuous_state_;
  std::vector<double> discrete_state_;
  std::vector<char> hit_;                        // per rate: hit at the current major step
  std::vector<SignalSlice> ports_;               // every block's inputs and outputs, side by side
  std::vector<Context::Slots> slots_;            // per block: where its ports and states live
  std::vector<const Block*> blocks_;             // per block
  std::vector<int> rate_;                        // per block
  std::vector<SignalSlice> continuous_outputs_;  // the continuous blocks' outputs, merged
  std::unique_ptr<Solver> solver_;
  std::unique_ptr<Continuous> continuous_;
  bool hold_mode_ = false;  // at stages: locating zero crossings
  std::vector<double> crossings_start_, crossings_end_, crossings_trial_;
  std::vector<double> crossings_lo_, crossings_hi_;  // the bracket while locating
  std::vector<double> interpolated_;
  double stage_crossing_ = 0;  // the earliest stage time at which a crossing showed
  std::atomic<bool> stop_requested_{false};
  static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be signal-safe");
  int calling_block_ = -1;  // the block whose code runs, and at what time
  double calling_time_ = 0;
  std::vector<std::int64_t> next_k_;
  std::vector<double> next_hit_;
};

}  // namespace blockflow
