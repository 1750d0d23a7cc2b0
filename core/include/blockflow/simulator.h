// Runs a compiled model. Each major step, like Simulink:
//
//   t = start
//   loop:
//     outputs of every block due at t, in execution order   (continuous ones always,
//                                                             but for those read only at hits)
//     check every signal is finite                           (else SimulationError)
//     log the columns due at t
//     enabled subsystems' enables, triggered subsystems' edges and blocks' resets at t;
//     if any changed or fired (an event): the outputs again, a second row at t, the
//     solver restarted (docs/events.md)
//     discrete updates of the blocks hit at t (and of the triggered subsystems that fired)
//     if t == stop or a block asked to stop: done
//     fixed-step solver:
//       t_next = min(next hit of any rate, next solver grid point, stop)
//       integrate the continuous states from t to t_next    (minor steps: continuous
//                                                             blocks' outputs only; rk4
//                                                             and heun take a large model
//                                                             in parts: OdeSystemParts)
//     error-controlled solver:
//       t_limit = min(next hit of a block's rate, stop)
//       one accepted step of at most t_limit - t            (its own step size)
//       if a zero-crossing function changed sign: find where on the dense output and
//         end the step there, so the next major step switches the block's mode
//       log the rows of `every` logs that fall inside the step, from the dense output
//     t = t_next
//
// Hit times and grid points are computed from integers (k * period + offset), never
// accumulated. What is called when is planned once (core/src/plan, RunPlan); all run-time
// state lives in the Simulation; the model is only read.
#pragma once

#include <atomic>
#include <functional>
#include <memory>

#include "blockflow/export.h"
#include "blockflow/log_sink.h"
#include "blockflow/metrics.h"
#include "blockflow/model.h"
#include "blockflow/solver.h"

// The engine's own: not exported (declared before BLOCKFLOW_API_BEGIN).
namespace blockflow::detail {
class Executor;
}

BLOCKFLOW_API_BEGIN

namespace blockflow {

struct RunSummary {
  double end_time = 0;
  long major_steps = 0;
  long rows = 0;
  SolverStats solver;       // steps, evaluations, Jacobians, factorisations
  long zero_crossings = 0;  // located and stepped to
  // Major steps at which a block's reset() changed its state or what its outputs show (an
  // integrator reset, or put on or taken off its limit): each wrote two rows.
  long events = 0;
  std::string stopped_by;            // the block whose stop_run() ended the run, or empty
  long algebraic_solves = 0;         // of the model's algebraic loops, all together
  long newton_iterations = 0;        // theirs
  std::vector<MetricValue> metrics;  // the model's, in order
};

struct SimulationOptions {
  // rk4 and heun integrate a model of more than twice this many calls per stage in parts
  // of about this many (see OdeSystemParts), each part's calls kept in the cache over a
  // step's stages; 0: never. Any value gives the same numbers.
  int calls_per_part = 2048;
};

class Simulation {
 public:
  explicit Simulation(const CompiledModel& model, const SimulationOptions& options = {});
  ~Simulation();
  // The blocks' Contexts point into its run-time state, which is not copied.
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Called about every few thousand major steps with the current time.
  using Progress = std::function<void(double time)>;

  // Runs from the model's start to its stop time, writing the logged rows to `log` (may be
  // null). On a non-finite signal, a solver failure or an exception from a block's code it
  // throws SimulationError (naming the block) after writing the rows so far.
  RunSummary run(LogSink* log, const Progress& progress = {});

  // A run in steps, driven from outside the model (an FMU's doStep, a co-simulation
  // master): start() initializes the blocks and computes the outputs at the start time;
  // advance_to(t) takes the run to t and computes the outputs there, without t's major
  // step (its row, its updates), which the next advance takes first, with what the blocks
  // read from outside as it is then; finish() ends the run. After something outside the
  // model that its blocks read has changed (an input block's value), refresh_outputs()
  // computes the outputs at the current time again, and the next advance treats the
  // instant as an event (the solver restarted). advance_to returns false when the run
  // ended before t: at its stop time, or by a block's stop_run(). Errors as run()'s; after
  // one the run is over (its resources released): another call throws std::logic_error
  // until the next start().
  void start(LogSink* log = nullptr);
  bool advance_to(double t, LogSink* log = nullptr);
  void refresh_outputs();
  RunSummary finish();
  double time() const;  // of the run in steps

  // Makes run() stop at its next major step with SimulationStopped, the rows so far written.
  // Async-signal-safe: a signal handler may call it while run() is running.
  void request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }

  // How many parts rk4 and heun integrate the model in (1: whole; see SimulationOptions).
  int stage_parts() const;

 private:
  std::atomic<bool> stop_requested_{false};
  static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be signal-safe");
  std::unique_ptr<detail::Executor> executor_;
};

}  // namespace blockflow

BLOCKFLOW_API_END
