// Runs a compiled model. Each major step, like Simulink:
//
//   t = start
//   loop:
//     outputs of every block due at t, in execution order   (continuous ones always,
//                                                             but for those read only at hits)
//     check every signal is finite                           (else SimulationError)
//     log the columns due at t
//     discrete updates of the blocks hit at t
//     if t == stop: done
//     (rk4 and heun on a model in parts: what the stages compute of the outputs, the
//     delays' outputs, their checks, logged values and the updates are made at the first
//     stage of the step from t, part after part, and the row logged after that step:
//     schedule_major_steps. The numbers, rows and faults are the same.)
//     fixed-step solver:
//       t_next = min(next hit of any rate, next solver grid point, stop)
//       integrate the continuous states from t to t_next    (minor steps: continuous
//                                                             blocks' outputs only; rk4
//                                                             and heun take a large model
//                                                             in parts: schedule_parts)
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

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "blockflow/log_sink.h"
#include "blockflow/metrics.h"
#include "blockflow/model.h"
#include "blockflow/solver.h"

namespace blockflow {

namespace detail {
class AlgebraicLoopSolver;
}

struct RunSummary {
  double end_time = 0;
  long major_steps = 0;
  long rows = 0;
  SolverStats solver;                // steps, evaluations, Jacobians, factorisations
  long zero_crossings = 0;           // located and stepped to
  long algebraic_solves = 0;         // of the model's algebraic loops, all together
  long newton_iterations = 0;        // theirs
  std::vector<MetricValue> metrics;  // the model's, in order
};

struct SimulationOptions {
  // rk4 and heun integrate a model of more than twice this many calls per stage in parts
  // of about this many (see OdeSystem::part_count), each part's calls kept in the cache
  // over a step's stages; 0: never. Any value gives the same numbers.
  int calls_per_part = 2048;
};

class Simulation {
 public:
  explicit Simulation(const CompiledModel& model, const SimulationOptions& options = {});
  ~Simulation();
  // The blocks' Contexts point into this object.
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Called about every few thousand major steps with the current time.
  using Progress = std::function<void(double time)>;

  // Runs from the model's start to its stop time, writing the logged rows to `log` (may be
  // null). On a non-finite signal, a solver failure or an exception from a block's code it
  // throws SimulationError (naming the block) after writing the rows so far.
  RunSummary run(LogSink* log, const Progress& progress = {});

  // Makes run() stop at its next major step with SimulationStopped, the rows so far written.
  // Async-signal-safe: a signal handler may call it while run() is running.
  void request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }

  // How many parts rk4 and heun integrate the model in (1: whole; see SimulationOptions).
  int stage_parts() const { return std::max(1, static_cast<int>(parts_.size())); }

 private:
  class Continuous;

  // One block's call: its code and its view of the run, side by side in a schedule's
  // array, so that a pass over a schedule reads memory in order and builds nothing.
  // 32 bytes: a pass over 100 000 blocks streams its calls from memory.
  struct BlockCall {
    const Block* block;
    Context context;
  };
  static_assert(sizeof(void*) != 8 || sizeof(BlockCall) == 32);
  using Schedule = std::vector<BlockCall>;

  // Sets what every Context of the next calls reads: the time and the states.
  void begin_evaluation(double t, double* x, double* dx, bool major) {
    evaluation_.time = t;
    evaluation_.state = x;
    evaluation_.derivatives = dx;
    evaluation_.major_step = major;
    evaluation_.hold_mode = !major && hold_mode_;
  }
  // Before outputs are computed at the continuous state x: its copy at the start of the
  // signal buffer, which state outputs are read from (a solver's stage built there is
  // already in place, and so is the state a fixed-step solver's step left there).
  void place_state(const double* x) {
    const bool placed = x == signals_.data() || (state_placed_ && x == continuous_state_.data());
    state_placed_ = false;
    if (!placed) std::copy_n(x, continuous_state_.size(), signals_.data());
  }
  // Every call of a block's code goes through one of these, so that a fault can name the
  // block: an exception leaving the block's code records it on its way out (no cost on
  // the way in).
  template <typename Method, typename... Extra>
  void call(BlockCall& call, Method method, Extra&&... extra) {
    try {
      (call.block->*method)(call.context, std::forward<Extra>(extra)...);
    } catch (...) {
      if (calling_block_ == nullptr) calling_block_ = call.block;  // else a loop's block
      throw;
    }
  }
  template <typename Method>
  void call_each(Schedule& schedule, Method method) {
    for (BlockCall& c : schedule) call(c, method);
  }
  // The calls of `blocks`; for their outputs, without those whose outputs are all states.
  enum class Calls { kOutputs, kOther };
  // `chosen`, if given, receives the index (in model.blocks) of each call.
  Schedule schedule(const std::vector<int>& blocks, Calls calls,
                    std::vector<int>* chosen = nullptr) const;
  // Fills the stage's calls; `minor_blocks`: the block of each minor call. Returns the
  // block of each stage call.
  std::vector<int> schedule_stage(const std::vector<int>& minor_blocks);
  // Cuts the stage's calls into parts (see OdeSystem::part_count) of about `calls_per_part`.
  void schedule_parts(const std::vector<int>& stage_blocks, int calls_per_part);
  class StageAccess;
  struct StageUse;
  // What the parts do of a major step (see call_part), or parts_take_major_steps_ false.
  void schedule_major_steps(const StageAccess& access, const std::vector<int>& part_of_call);
  std::vector<int> delays_into_parts(const StageUse& use, const std::vector<int>& hit_rest,
                                     const std::vector<int>& position) const;
  bool place_updates(const StageUse& use, const std::vector<int>& moved_to,
                     const std::vector<int>& computed_in);
  // The stage's runs [first_run, end_run), the first from stage call `first_call`: their
  // outputs (unless `outputs` is false: at a step's first stage they are current), and
  // their derivatives (unless `derivatives` is false).
  // Inlined: the stage's pass is the solver's innermost loop, the flags constants there.
  [[gnu::always_inline]] void call_runs(std::size_t first_call, std::size_t first_run,
                                        std::size_t end_run, bool outputs,
                                        bool derivatives = true) {
    BlockCall* c = stage_calls_.data() + first_call;
    const StageRun* end_runs = stage_runs_.data() + end_run;
    for (const StageRun* run = stage_runs_.data() + first_run; run != end_runs; ++run) {
      if (outputs) {
        for (BlockCall* end = c + run->outputs; c != end; ++c) call(*c, &Block::output);
      } else {
        c += run->outputs;
      }
      if (derivatives) {
        for (BlockCall* end = c + run->derivatives; c != end; ++c) call(*c, &Block::derivatives);
      } else {
        c += run->derivatives;
      }
    }
  }
  // A solver stage's outputs and derivatives, in one pass.
  void call_stage() { call_runs(0, 0, stage_runs_.size(), true); }
  struct StagePart;
  // A stage of a part: at stage 0 of a step (outputs current) its derivatives only; after
  // a major step taken in parts, first that step's outputs in the part, their check and
  // captures, and the hit's updates.
  void call_part(const StagePart& part, int stage, bool outputs_current);
  void major_step_in_part(const StagePart& part);
  // Integrated in parts, a major step at t computes only what the parts do not (see
  // schedule_major_steps), checks and captures it, and leaves the rest to the step from t. False
  // if a signal it checked is not finite: nothing is left pending then, and the major step
  // is to be taken whole (its check reports the fault).
  bool begin_major_step_in_parts(double t, bool hit, LogSink* log, bool first);
  // After the step from a major step taken in parts: its row and metrics.
  void end_major_step_in_parts();
  // A major step taken in parts that a stop request overtook: taken whole after all.
  void take_pending_major_step_whole();
  RunSummary run_steps(LogSink* log, const Progress& progress);
  // A major step's outputs, check, row and metrics, whole (the updates are the caller's).
  void major_step_at_hit(double t, LogSink* log, bool first);
  void major_step_between_hits(double t, LogSink* log, bool first);
  // Adds the metrics due at t: those of continuous signals, and held ones at their hits;
  // `all`, every one (at the ends of the run).
  void add_metrics(double t, bool all);
  // The outputs of the major calls due at t (a discrete block not hit holds its own).
  void compute_outputs(double t);
  // Every signal, or (between hits) the outputs computed at every step only.
  void check_finite(double t, bool everything) const;
  // Throws SimulationError naming the first block, in execution order, whose output is
  // not finite (kept out of check_finite, which runs at every major step).
  [[noreturn, gnu::cold]] void report_non_finite(double t) const;
  // The same for a fault in a part's outputs at a major step taken in parts: every signal
  // computed before them was checked, so the first one is theirs.
  [[noreturn, gnu::cold]] void report_non_finite(const StagePart& part, double t) const;
  // Throws SimulationError if an output of block b is not finite.
  void check_outputs_finite(int b, double t) const;
  // The row of the columns due at t (those of the rates set in `hit`), if any is, with
  // column i's value(i); write_row takes the signals themselves.
  template <typename Value>
  void log_row(LogSink& log, double t, const std::vector<char>& hit, Value value);
  void write_row(LogSink& log, double t);
  // As add_metrics, with metric i's value(i).
  template <typename Value>
  void add_metric_values(double t, const std::vector<char>& hit, bool all, Value value);
  // Continuous blocks' outputs at a stage (t, x), holding their modes.
  void minor_outputs(double t, double* x);
  void evaluate_crossings(double t, double* x, std::vector<double>& g);
  // Error-controlled integration from t to at most t_limit; returns the time reached.
  double integrate_adaptive(double t, double t_limit, LogSink* log, RunSummary& summary);
  // The fraction of the step (t, h) just past the earliest crossing in (0, hi]; the
  // crossing functions at hi are in crossings_end_.
  double locate_crossing(double t, double h, double hi);
  void watch_stage(double t, double* x);
  static bool sign_changed(double a, double b);
  void log_inside_step(double t0, double h, double t1, LogSink& log);
  // The metrics that reduce the inside of a step (MetricAccumulator::add_step), over the
  // step (t0, t1] just taken, of size h before a crossing ended it at t1: the signals they
  // read at its quarters, and wherever else they ask.
  void measure_inside_step(double t0, double h, double t1);
  // The measured signals at `time` in the step, from its dense output.
  void evaluate_measured(double time, double t0, double h, double t1);
  [[noreturn]] void solver_failed(const SolverFailure& failure, double t) const;

  const CompiledModel& model_;
  std::vector<double> signals_;
  std::vector<double> continuous_state_;
  std::vector<double> discrete_state_;
  std::vector<double> modes_, scratch_;  // per run, as the states (see Context)
  std::vector<char> hit_;                // per rate: hit at the current major step
  // Every block's inputs and outputs, side by side, and the states of those that have them
  // (see Context).
  std::vector<SignalSlice> ports_;
  detail::Evaluation evaluation_;
  std::vector<BlockCall> calls_;  // per block, in model order
  // The model's schedules (see CompiledModel), as calls.
  Schedule constant_calls_, major_calls_, continuous_calls_, every_step_calls_, minor_calls_,
      derivative_calls_, update_calls_, crossing_calls_;
  std::vector<int> major_rates_, update_rates_;  // per major and update call: its block's rate
  // The minor calls' outputs with the derivative calls among them (see schedule_stage).
  Schedule stage_calls_;
  struct StageRun {
    int outputs;      // the next calls for their outputs,
    int derivatives;  // then as many for their derivatives
  };
  std::vector<StageRun> stage_runs_;
  // A part of the stage's calls (see schedule_parts): its runs, its states, and the
  // signals it shares with later parts. A signal written by one part and read by a later
  // one is saved after each of the writer's stages and put back before the same stage of
  // the reader, which would otherwise see the writer's last stage.
  struct SharedSignal {
    int offset;  // in the signal buffer
    int slot;    // in part_values_, per stage
  };
  // A logged or measured signal's value at a major step taken in parts.
  struct Capture {
    int offset;  // in the signal buffer
    int slot;    // in captured_
  };
  struct StagePart {
    std::size_t first_call = 0, first_run = 0, end_run = 0;
    std::vector<StateRange> states;
    std::vector<SharedSignal> saves, restores;
    // For a major step taken in parts (see schedule_major_steps): the hit's outputs of
    // discrete blocks it makes first ([first_hit_call, end_hit_call) in part_hit_calls_),
    // what it and its output calls write (merged ranges, checked finite), the logged and
    // measured signals among that, the hit's updates (in update_calls_) made after those
    // outputs, and the blocks of those calls in execution order.
    std::size_t first_hit_call = 0, end_hit_call = 0;
    std::vector<SignalSlice> outputs;
    std::vector<Capture> captures;
    std::vector<int> updates;
    std::vector<int> blocks;
  };
  std::vector<StagePart> parts_;
  int shared_signals_ = 0;
  std::vector<double> part_values_;  // per stage, per shared signal
  // Integrated in parts, a major step's outputs that the stages compute too are computed at
  // the step's first stage, part after part, not in a pass over the whole model before it
  // (see schedule_major_steps); so are the hit's updates. `major_*`: that pending major step.
  bool parts_take_major_steps_ = false;  // the model allows it
  bool major_steps_in_parts_ = false;    // and this run does it
  bool major_due_ = false;
  double major_time_ = 0;
  bool major_first_ = false;  // the run's first major step: every metric starts
  LogSink* major_log_ = nullptr;
  std::vector<char> major_hit_;  // hit_ at that step (all 0 between hits)
  // The major step's calls that the parts do not make (with the rate of each, at a hit),
  // the signals it checks, and the logged and measured ones it captures.
  Schedule hit_rest_calls_, between_hits_rest_calls_;
  std::vector<int> hit_rest_rates_;
  std::vector<SignalSlice> hit_rest_checked_, between_hits_rest_checked_;
  std::vector<Capture> rest_captures_;
  std::vector<double> captured_;  // per log column, then per metric
  Schedule part_hit_calls_;       // see StagePart
  std::vector<int> part_hit_rates_;
  std::vector<SignalSlice> every_step_outputs_;  // what changes between hits, merged
  // One per algebraic loop: in the schedules, its call stands for the loop's blocks.
  std::vector<std::unique_ptr<detail::AlgebraicLoopSolver>> loop_solvers_;
  std::vector<BlockCall> loop_calls_;
  std::unique_ptr<Solver> solver_;
  std::unique_ptr<Continuous> continuous_;
  bool hold_mode_ = false;  // at stages: locating zero crossings
  // The signal buffer's copy of the state is continuous_state_, left there by the step just
  // taken (Solver::leaves_state_in_stage), until the next place_state.
  bool state_placed_ = false;
  std::vector<double> crossings_start_, crossings_end_, crossings_trial_;
  std::vector<double> crossings_lo_, crossings_hi_;  // the bracket while locating
  std::vector<double> interpolated_;
  static constexpr double kNotDue = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> row_;  // the row being logged
  std::vector<MetricAccumulator> metrics_;
  std::vector<int> steps_measured_;                   // the metrics that reduce the inside of steps
  std::vector<std::array<double, 4>> step_quarters_;  // theirs, at a step's quarters
  Schedule metric_calls_;            // what the metrics read, to evaluate inside a step
  bool logs_every_step_ = false;     // a log without `every`
  bool metrics_every_step_ = false;  // a metric of a continuous signal
  long rows_ = 0;
  double stage_crossing_ = 0;  // the earliest stage time at which a crossing showed
  std::atomic<bool> stop_requested_{false};
  static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be signal-safe");
  const Block* calling_block_ = nullptr;  // the block whose code threw (at evaluation_.time)
  std::vector<std::int64_t> next_k_;
  std::vector<double> next_hit_;
};

}  // namespace blockflow
