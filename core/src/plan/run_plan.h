// The run plan: what a Simulation calls, in which order, at each kind of evaluation, as plain
// data. A pure function of the compiled model and the options (plan_run), so that it can be
// tested without running anything; the executor (core/src/run) only reads it.
//
//   constant         once, at the start
//   major            at a major step with a hit (discrete calls only at their rate's hits)
//   every_step       at a major step without a hit: what changes between hits
//   stage            a solver stage: the minor outputs with the derivatives among them
//   updates          after a hit's row, those of the rates hit
//   step_updates     after every major step's row, the continuous blocks' (a memory of the
//                    past major steps: Configuration::set_updated_at_major_steps)
//   crossings        the zero-crossing functions, at the ends of a step and while locating
//   resets           after every major step's row, the blocks that may reset their state
//   continuous       every continuous output, for a row logged inside a step
//   measured         what continuous metrics read, evaluated inside a step
#pragma once

#include <vector>

#include "blockflow/model.h"
#include "blockflow/solver.h"

namespace blockflow::detail {

// One call in a list: a block's code, or an algebraic loop's solver, which computes the
// outputs of all the loop's blocks (its call stands where its first block is due).
struct PlannedCall {
  int block = 0;  // whose call it is; for a loop's, the block whose place it takes
  int loop = -1;  // the loop in CompiledModel::algebraic_loops, or -1
};

// A stage's calls come in runs: `outputs` calls for their outputs, then `derivatives` calls
// for their derivatives.
struct StageRun {
  int outputs = 0;
  int derivatives = 0;
};

// A signal written by one part and read by a later one: saved after each of the writer's
// stages, put back before the same stage of the reader (which would otherwise see the
// writer's last stage).
struct SharedSignal {
  int offset = 0;  // in the signal buffer
  int slot = 0;    // among the shared signals, per stage
};

// A part of the stage (see OdeSystemParts): its runs [first_run, end_run), the first from
// stage call `first_call`, its states, and the signals it shares with other parts.
struct StagePart {
  std::size_t first_call = 0, first_run = 0, end_run = 0;
  std::vector<StateRange> states;
  std::vector<SharedSignal> saves, restores;
};

struct RunPlan {
  std::vector<PlannedCall> constant;
  std::vector<PlannedCall> major;
  std::vector<int> major_rates;  // per major call: its block's rate (kContinuousRate: always)
  std::vector<PlannedCall> continuous;
  std::vector<PlannedCall> every_step;
  std::vector<PlannedCall> minor;  // the stage's output calls, in order
  std::vector<PlannedCall> derivatives;
  std::vector<PlannedCall> updates;
  std::vector<int> update_rates;  // per update call
  std::vector<PlannedCall> step_updates;
  std::vector<PlannedCall> crossings;
  std::vector<PlannedCall> resets;
  std::vector<PlannedCall> measured;
  // The stage: output calls (PlannedCall::loop as in `minor`) and derivative calls, in runs.
  std::vector<PlannedCall> stage;
  std::vector<StageRun> stage_runs;
  // Empty: the stage is integrated whole.
  std::vector<StagePart> parts;
  int shared_signals = 0;
  // What changes between hits (the state's copy, the every-step outputs), as a few ranges
  // of the signal buffer, for the finiteness check of a major step without a hit.
  std::vector<SignalSlice> changing_between_hits;
};

struct PlanOptions {
  // A model of more than twice this many calls per stage is cut into parts of about this
  // many (see SimulationOptions::calls_per_part); 0: never.
  int calls_per_part = 2048;
};

RunPlan plan_run(const CompiledModel& model, const PlanOptions& options = {});

}  // namespace blockflow::detail
