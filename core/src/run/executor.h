// The executor: walks a RunPlan over a compiled model (see blockflow/simulator.h for the
// step loop). Behind Simulation; all run-time state lives here, the model and the plan are
// only read. Its member functions are defined by job:
//   executor.cpp     the run, the step loop, major steps, rows and metrics
//   inside_step.cpp  inside an error-controlled step: zero crossings located, rows logged
//                    and metrics measured from the dense output
//   faults.cpp       run-time fault reports, naming the block
//   conditional.cpp  enabled and triggered subsystems: their blocks' calls gated, their
//                    enables and triggers decided
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "algebraic_loop_solver.h"
#include "blockflow/detail/block_internals.h"
#include "blockflow/simulator.h"
#include "plan/run_plan.h"

namespace blockflow::detail {

// A time in a message: every digit, so the user can restart or plot exactly there.
std::string time_text(double t);

class Executor {
 public:
  Executor(const CompiledModel& model, const SimulationOptions& options,
           const std::atomic<bool>& stop_requested);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  RunSummary run(LogSink* log, const Simulation::Progress& progress);
  // A run in steps (see Simulation::start).
  void start(LogSink* log);
  bool advance(double until, LogSink* log);
  void refresh_outputs();
  RunSummary finish();
  double time() const { return stepping_.t; }
  // df/dx at the start of a run (the blocks initialized, every output computed there),
  // dense, column by column: with `analytic`, the blocks' own partials in the columns they
  // give (OdeSystem::jacobian) and central differences in the others; without, central
  // differences in all. What the solvers' Jacobian is checked against.
  std::vector<double> start_jacobian(bool analytic);
  int stage_parts() const { return std::max(1, static_cast<int>(plan_.parts.size())); }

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
    evaluation_.after_crossing = major && after_crossing_;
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
  // A planned call list as calls (a loop's call: its solver's).
  Schedule schedule(const std::vector<PlannedCall>& planned) const;
  // The stage's runs [first_run, end_run), the first from stage call `first_call`: their
  // outputs (unless `outputs` is false: at a step's first stage they are current), and
  // their derivatives.
  // Inlined: the stage's pass is the solver's innermost loop, the flag a constant there.
  [[gnu::always_inline]] void call_runs(std::size_t first_call, std::size_t first_run,
                                        std::size_t end_run, bool outputs) {
    BlockCall* c = stage_calls_.data() + first_call;
    const StageRun* end_runs = plan_.stage_runs.data() + end_run;
    for (const StageRun* run = plan_.stage_runs.data() + first_run; run != end_runs; ++run) {
      if (outputs) {
        for (BlockCall* end = c + run->outputs; c != end; ++c) call(*c, &Block::output);
      } else {
        c += run->outputs;
      }
      for (BlockCall* end = c + run->derivatives; c != end; ++c) call(*c, &Block::derivatives);
    }
  }
  // A solver stage's outputs and derivatives, in one pass.
  void call_stage() { call_runs(0, 0, plan_.stage_runs.size(), true); }
  // A stage of a part (see OdeSystemParts): at stage 0 of a step (outputs current) its
  // derivatives only.
  void call_part(const StagePart& part, int stage, bool outputs_current);
  // Calls `body`; an exception from a block's code leaves as a SimulationError naming it.
  template <typename Call>
  auto guarded(Call&& body);
  // guarded(), and a run in steps that throws is over.
  template <typename Call>
  auto stepped(Call&& body);
  void restart_run();
  // The run's steps: begun (the blocks initialized at the start time), advanced to `pause`
  // (infinity: to the end; returns false when paused there, before its major step), ended
  // (the summary).
  void begin_steps(LogSink* log);
  bool advance_steps(LogSink* log, const Simulation::Progress& progress, double pause);
  RunSummary end_steps();
  // The outputs at t as its major step computes them, for a master that reads them before
  // it (a run in steps): no row, no update.
  void show_outputs(double t);
  double earliest_hit() const;     // of any rate
  OdeSystem& continuous_system();  // what the solver integrates
  // Makes the run's resources (Block::make_run_resource), then initializes every block.
  void initialize_blocks();
  void release_resources();
  // The earliest of the blocks' own next time events after t (Block::next_time_event).
  double next_block_time_event(double t);
  // A major step's outputs, check, row and metrics; between hits also the step updates (at
  // a hit the updates are the caller's).
  void major_step_at_hit(double t, LogSink* log, bool first);
  void major_step_between_hits(double t, LogSink* log, bool first);
  // The outputs of a major step without a hit: those that change between hits.
  void outputs_between_hits(double t);
  // The enables, triggers and resets due at the major step t (Block::reset), from the outputs
  // computed there (`at_hit`: by compute_outputs); returns whether any changed: an event, after
  // which the caller computes the outputs again and writes the instant's second row. Restarts the
  // solver.
  bool reset_states(double t, bool at_hit);
  // Counts an event (a located crossing or a reset) at t of `who`'s (a block's index, or
  // -1 - the index of a conditional subsystem), and stops a run whose events recur closer than
  // min_event_interval too many times in a row (Zeno).
  void note_event(double t, int who);
  // The block whose call list entry has this Context's ports.
  const CompiledBlock& block_of(const void* ports) const;

  // conditional.cpp
  class GatedMember;
  // Puts each conditional subsystem's blocks behind a gate, in calls_ (before the schedules).
  void gate_conditional_subsystems();
  // Each enabled subsystem's enable at the start of a run, and the outputs there; each
  // trigger's level there (no edge at the start, as Simulink's).
  void start_conditions(double t);
  // Each enable and trigger from its signal now (a major step's outputs computed): returns
  // whether an enable changed or a trigger fired (an event, but at the start), states or
  // outputs reset as the subsystem asks. A fired subsystem runs until finish_triggers().
  bool decide_conditions(bool at_start);
  // After a major step's updates: closes the gates of the triggered subsystems that ran,
  // and forgets the edges seen at it.
  void finish_triggers();
  // Sets enabled subsystem g's outports to 0, keeping what its blocks had there; and back.
  void zero_outports(std::size_t g);
  void restore_outports(std::size_t g);
  void initialize_members(const ConditionalSubsystem& e);
  // Adds the metrics due at t: those of continuous signals, and held ones at their hits;
  // `all`, every one (at the ends of the run).
  void add_metrics(double t, bool all);
  // The outputs of the major calls due at t (a discrete block not hit holds its own).
  void compute_outputs(double t);
  // Every signal, or (between hits) the outputs computed at every step only.
  void check_finite(double t, bool everything) const;
  // The row of the columns due at t (those of the rates set in hit_), if any is.
  void write_row(LogSink& log, double t);
  // Continuous blocks' outputs at a stage (t, x), holding their modes.
  void minor_outputs(double t, double* x);

  // inside_step.cpp
  void evaluate_crossings(double t, double* x, std::vector<double>& g);
  // Whose crossing function changed sign between crossings_start_ and g (as note_event's
  // `who`), or kNobody.
  int crossing_source(const std::vector<double>& g) const;
  static constexpr int kNobody = std::numeric_limits<int>::min();
  // Error-controlled integration from t to at most t_limit; returns the time reached, and
  // sets after_crossing_ when it ends just past a located crossing.
  double integrate_adaptive(double t, double t_limit, LogSink* log, RunSummary& summary);
  // The fraction of the step (t, h) just past the earliest crossing in (0, hi]; the
  // crossing functions at hi are in crossings_end_.
  double locate_crossing(double t, double h, double hi);
  void watch_stage(double t, double* x);
  // Whether the dense output shows the sign change a stage saw (stage_crossing_): at the
  // stage, or at a point before it, kept in stage_bracket_ (a fraction of the step) with
  // the crossing functions there in crossings_end_.
  bool confirm_stage_crossing(double t, double h);
  bool strictly_crossed() const;
  static bool sign_changed(double a, double b);
  // Of the other sign, neither at 0: a function left at exactly zero has not crossed.
  static bool strictly_opposite(double a, double b);
  void log_inside_step(double t0, double h, double t1, LogSink& log);
  // The metrics that reduce the inside of a step (MetricAccumulator::add_step), over the
  // step (t0, t1] just taken, of size h before a crossing ended it at t1: the signals they
  // read at its quarters, and wherever else they ask.
  void measure_inside_step(double t0, double h, double t1);
  // The measured signals at `time` in the step, from its dense output.
  void evaluate_measured(double time, double t0, double h, double t1);

  // faults.cpp
  // Throws SimulationError naming the first block, in execution order, whose output is
  // not finite (kept out of check_finite, which runs at every major step).
  [[noreturn, gnu::cold]] void report_non_finite(double t) const;
  // Throws SimulationError if an output of block b is not finite.
  void check_outputs_finite(int b, double t) const;
  [[noreturn]] void solver_failed(const SolverFailure& failure, double t) const;
  // Inside a catch handler for an exception from a block's code: throws a SimulationError
  // naming the block whose code threw (rethrows the exception if none did).
  [[noreturn]] void block_threw() const;

  const CompiledModel& model_;
  const RunPlan plan_;
  const std::atomic<bool>& stop_requested_;
  std::vector<double> signals_;
  std::vector<double> continuous_state_;
  std::vector<double> discrete_state_;
  std::vector<double> modes_, scratch_;                  // per run, as the states (see Context)
  std::vector<std::unique_ptr<RunResource>> resources_;  // per block that holds one
  std::vector<RunResource*> resource_pointers_;          // what Contexts read
  std::vector<int> time_event_blocks_;                   // those with time events of their own
  std::vector<char> hit_;                                // per rate: hit at the current major step
  // Every block's inputs and outputs, side by side, and the states of those that have them
  // (see Context).
  std::vector<SignalSlice> ports_;
  Evaluation evaluation_;
  std::vector<BlockCall> calls_;  // per block, in model order
  // One per algebraic loop: in the schedules, its call stands for the loop's blocks.
  std::vector<std::unique_ptr<AlgebraicLoopSolver>> loop_solvers_;
  GivenAlgebraic given_algebraic_;  // set while a DAE solver evaluates (DaeSystem::residuals)
  // Per conditional subsystem: whether it runs now (its gates read it): an enabled one
  // while enabled, a triggered one at the major step it fired at. Its blocks' gates.
  std::vector<char> running_;
  std::vector<std::unique_ptr<GatedMember>> gates_;
  // Per triggered subsystem: its signal > 0 when last seen; an edge seen at this major step
  // that has not run it yet (its parent disabled).
  std::vector<char> trigger_high_;
  std::vector<char> trigger_pending_;
  std::vector<char> outports_zeroed_;               // per enabled subsystem
  std::vector<std::vector<double>> held_outports_;  // what was there before
  std::vector<BlockCall> loop_calls_;
  // The plan's call lists, as calls.
  Schedule constant_calls_, major_calls_, continuous_calls_, every_step_calls_, minor_calls_,
      derivative_calls_, update_calls_, step_update_calls_, crossing_calls_, measured_calls_,
      stage_calls_, reset_calls_;
  std::vector<double> part_values_;  // per stage, per shared signal (see SharedSignal)
  std::unique_ptr<Solver> solver_;
  std::unique_ptr<Continuous> continuous_;
  bool hold_mode_ = false;  // at stages: locating zero crossings
  // The step just taken ended at a located crossing, or a block reset its state at its end.
  bool after_crossing_ = false;
  bool events_possible_ = false;  // blocks that reset, or conditional subsystems: reset_states()
  const void* stop_request_ = nullptr;  // the ports of the block that called stop_run()
  double last_event_ = -std::numeric_limits<double>::infinity();
  long events_in_a_row_ = 0;  // each within min_event_interval of the one before
  long events_ = 0;           // major steps at which a reset() changed something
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
  bool logs_every_step_ = false;                      // a log without `every`
  bool metrics_every_step_ = false;                   // a metric of a continuous signal
  long rows_ = 0;
  double stage_crossing_ = 0;             // the earliest stage time at which a crossing showed
  double stage_bracket_ = 0;              // see confirm_stage_crossing
  const Block* calling_block_ = nullptr;  // the block whose code threw (at evaluation_.time)
  // The step loop's state between advances of a run in steps (see advance_steps).
  struct Stepping {
    bool adaptive = false;  // an error-controlled solver, and states to integrate
    bool leaves_state_in_stage = false;
    bool ended = false;  // at the stop time, or stopped by a block
    double t = 0;
    double next_event = 0;  // the earliest next hit
    std::int64_t grid_k = 0;
    double grid_next = 0;  // the fixed-step solver's next grid point
    RunSummary summary;
  };
  Stepping stepping_;
  bool started_ = false;         // a run in steps, between start() and finish()
  bool inputs_changed_ = false;  // refresh_outputs() since the last advance
  std::vector<std::int64_t> next_k_;
  std::vector<double> next_hit_;
};

}  // namespace blockflow::detail
