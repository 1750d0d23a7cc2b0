// A compiled model: every port resolved to a slice of one signal buffer, widths and sample
// times propagated, blocks sorted by direct feedthrough. Immutable once built; a
// Simulation keeps all run-time state apart, so one model runs many times, concurrently.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "blockflow/block.h"
#include "blockflow/block_arena.h"
#include "blockflow/diagram.h"
#include "blockflow/error.h"
#include "blockflow/export.h"
#include "blockflow/metrics.h"
#include "blockflow/sample_time.h"
#include "blockflow/solver.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

// A block's rate: an index into CompiledModel::rates, or one of these.
inline constexpr int kContinuousRate = -1;
inline constexpr int kConstantRate = -2;

// An output (or input) port of a block: indices into CompiledModel::blocks and its ports.
struct PortRef {
  int block = -1;
  int port = -1;
};

struct CompiledBlock {
  std::unique_ptr<Block> block;
  std::string name;
  std::string type;
  std::string origin;  // whose code it runs: "built-in" or "plugin NAME (FILE)"
  SourceLocation where;
  // Views of the model's port arrays (CompiledModel::input_slices, ...): one array for all
  // blocks, not three per block (a large model has 10^5 blocks).
  std::span<const SignalSlice> inputs;   // the slice of the output driving each input
  std::span<const SignalSlice> outputs;  // its own outputs (a state output's: its state's)
  std::span<const PortRef> drivers;      // per input: the output driving it
  // The parameters as written, (name, expression): for pictures and messages.
  std::vector<std::pair<std::string, std::string>> parameters;
  SampleTime sample_time = SampleTime::inherited();  // resolved: never inherited
  int rate = kContinuousRate;
  int continuous_offset = 0;
  int continuous_size = 0;
  int discrete_offset = 0;
  int discrete_size = 0;
  int mode_offset = 0;
  int mode_count = 0;
  int scratch_offset = 0;
  int scratch_size = 0;
  int zero_crossing_offset = 0;
  int zero_crossing_count = 0;
  bool computes_outputs = true;         // false: its outputs are all state outputs; never called
  bool updated_at_major_steps = false;  // see Configuration::set_updated_at_major_steps
  bool resets_state = false;            // see Configuration::set_resets_state
  bool supplies_jacobian = false;       // see Block::jacobian
  bool has_time_events = false;         // see Block::next_time_event
  int resource = -1;  // its index among the run's resources (Block::make_run_resource), or -1
  // The innermost conditional subsystem it is in (CompiledModel::conditional_subsystems).
  int conditional_subsystem = -1;
};

struct LogColumn {
  std::string name;            // CSV column
  int offset = 0;              // in the signal buffer
  int rate = kContinuousRate;  // kContinuousRate: every major step; else an index in rates
  int block = 0;               // the block whose output is logged
};

struct CompiledMetric {
  std::string name;
  MetricSpec spec;             // the reduction, its window, and whether the signal is held
  int offset = 0;              // of the signal, in the signal buffer
  int block = 0;               // whose output it is
  int rate = kContinuousRate;  // its block's: a held signal is sampled at its hits only
  SourceLocation where;
};

// A cycle of direct feedthrough (an algebraic loop), solved at each evaluation by Newton's
// method: the values of the cut outputs are the unknowns; one pass over the blocks, in
// order, computes them again from a guess, and the solution is where they agree. An
// algebraic output (Block::declare_algebraic_output) is always cut, and its residual is
// not what the pass computes for it but the input it drives to zero.
struct AlgebraicLoop {
  std::vector<int> blocks;    // in the order one pass evaluates them
  std::vector<PortRef> cuts;  // the outputs whose values are guessed
  // Per cut: for an algebraic output, the input of its block it drives to zero; else -1.
  std::vector<int> residual_inputs;
  // A continuous loop whose cuts are all algebraic outputs, or under a DAE solver (ida) any
  // continuous loop: where its elements start among the model's algebraic variables
  // (CompiledModel::algebraic_size); else -1.
  int algebraic_offset = -1;
  int elements = 0;      // signal elements guessed: the unknowns
  std::string names;     // "'sum', 'gain'", for messages
  SourceLocation where;  // its first block's
};

// A conditional subsystem (docs/events.md). Enabled: its blocks run while its signal is
// positive; while it is not, their continuous states are frozen, their discrete states not
// updated, their outputs held (or 0). Triggered: its blocks run once at each edge of its
// signal (outputs, then updates) and hold their outputs in between.
struct ConditionalSubsystem {
  std::string path;
  SourceLocation where;                // the <subsystem>
  PortRef signal;                      // its enable or trigger: a scalar output outside it
  int signal_offset = 0;               // in the signal buffer
  std::optional<TriggerEdge> trigger;  // a triggered subsystem's edge; none: enabled
  int parent = -1;                     // the conditional subsystem it is in, or -1
  bool reset_states = false;           // states_when_enabling="reset": initialised at each enable
  bool reset_outputs = false;          // outputs_when_disabled="reset": 0 while disabled
  std::vector<int> blocks;             // its own and those of the subsystems inside it
  std::vector<PortRef> outports;       // the outputs behind its outports
  std::vector<SignalSlice> outport_slices;  // theirs, in the signal buffer

  // "enabled subsystem 'path'", as messages name it.
  std::string title() const {
    return (trigger ? "triggered subsystem '" : "enabled subsystem '") + path + "'";
  }
};

// A warning of the compiler's, printed by the runner even under --quiet.
struct CompileWarning {
  SourceLocation where;
  std::string message;
};

struct CompiledModel {
  std::string name;
  std::string file;
  BlockArena::Handle arena;           // where the blocks live
  std::vector<CompiledBlock> blocks;  // as declared
  // Behind each block's inputs, outputs and drivers: every block's, block after block.
  std::vector<SignalSlice> input_slices;
  std::vector<SignalSlice> output_slices;
  std::vector<PortRef> input_drivers;
  // All blocks, sorted by direct feedthrough; a block whose outputs are called apart (see
  // Block::output) once per call. What is called when is planned from it (core/src/plan).
  std::vector<int> execution_order;
  std::vector<SampleTime> rates;       // the distinct discrete rates, fastest first
  std::vector<char> rate_runs_blocks;  // per rate: false for a rate that only logs use
  std::vector<LogColumn> logs;
  std::vector<CompiledMetric> metrics;
  std::vector<FigureDefinition> figures;  // checked: every plotted signal is a log column
  // The signal buffer begins with a copy of the continuous state (continuous_state_size
  // values), the one at which the outputs were last computed: state outputs are slices of it.
  int signal_size = 0;
  int continuous_state_size = 0;
  int discrete_state_size = 0;
  int mode_count = 0;
  int scratch_size = 0;
  int zero_crossing_size = 0;
  int resource_count = 0;  // blocks that hold a RunResource

  double start_time = 0;
  double stop_time = 10;
  double step = 1e-3;  // the solver's major step (fixed-step solvers)
  std::string solver = "rk4";
  SolverSettings solver_settings;    // error-controlled solvers
  bool zero_crossings = true;        // located by error-controlled solvers
  bool has_continuous_part = false;  // any continuous block: the solver's grid is used

  std::vector<ConditionalSubsystem> conditional_subsystems;  // enclosing ones first
  // Each one's enable or trigger signal is a crossing function, after the blocks' own.
  int condition_crossing_offset = 0;

  std::vector<AlgebraicLoop> algebraic_loops;
  std::vector<int> loop_of_block;  // per block: its loop in algebraic_loops, or -1
  // The algebraic variables: the elements of the loops with an algebraic_offset, loop after
  // loop (what a DAE solver integrates beside the continuous state).
  int algebraic_size = 0;
  double algebraic_tolerance = 1e-12;  // on each unknown, relative to max(1, |value|)
  int algebraic_iterations = 50;       // Newton iterations per solve, at most
  // Events (located crossings, resets) closer than this to the one before, more than
  // max_consecutive_events times in a row, stop the run (Zeno behaviour).
  double min_event_interval = 1e-10;
  long max_consecutive_events = 1000;
  std::vector<CompileWarning> warnings;
};

}  // namespace blockflow

BLOCKFLOW_API_END
