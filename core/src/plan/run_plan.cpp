#include "plan/run_plan.h"

#include <algorithm>

#include "dependence.h"
#include "plan/stage_parts.h"

namespace blockflow::detail {
namespace {

bool is_continuous(const CompiledBlock& b) {
  return b.rate == kContinuousRate;
}

// The model's blocks by role, in execution order (a block called once per output appears in
// the output lists once per call; in the others once, where its first output call is).
struct BlockLists {
  std::vector<int> constant, major, continuous, derivatives, updates, step_updates, crossings,
      resets;
  std::vector<int> minor, every_step, measured;
};

// Per block, per input: read by its output call (inputs_read_by_outputs), side by side.
struct InputsRead {
  explicit InputsRead(const CompiledModel& model) {
    first.reserve(model.blocks.size() + 1);
    for (const CompiledBlock& cb : model.blocks) {
      first.push_back(read.size());
      const std::vector<char> of_block = inputs_read_by_outputs(*cb.block);
      read.insert(read.end(), of_block.begin(), of_block.end());
    }
    first.push_back(read.size());
  }
  bool operator()(int block, std::size_t input) const {
    return read[first[static_cast<std::size_t>(block)] + input] != 0;
  }
  std::vector<std::size_t> first;
  std::vector<char> read;
};

// The continuous blocks among `roots` and, back through the inputs read at the same instant
// (direct feedthrough), whatever they read; in execution order. A block for which
// reads_all(b) holds reads all its inputs, with feedthrough or not.
template <typename ReadsAll>
std::vector<int> continuous_closure(const CompiledModel& model, const InputsRead& reads,
                                    const std::vector<int>& continuous,
                                    const std::vector<int>& roots, ReadsAll reads_all) {
  std::vector<char> needed(model.blocks.size(), 0);
  std::vector<int> stack;
  auto need = [&](int b) {
    if (!needed[b] && is_continuous(model.blocks[b])) {
      needed[b] = 1;
      stack.push_back(b);
    }
  };
  for (int b : roots) need(b);
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    const bool all = reads_all(b);
    const CompiledBlock& cb = model.blocks[b];
    for (std::size_t p = 0; p < cb.drivers.size(); ++p) {
      if (all || reads(b, p)) need(cb.drivers[p].block);
    }
  }
  std::vector<int> closure;
  for (int b : continuous) {
    if (needed[b]) closure.push_back(b);
  }
  return closure;
}

BlockLists block_lists(const CompiledModel& model) {
  BlockLists lists;
  std::vector<char> seen(model.blocks.size(), 0);
  for (int b : model.execution_order) {
    const CompiledBlock& cb = model.blocks[b];
    if (cb.rate == kConstantRate) {
      lists.constant.push_back(b);
      continue;
    }
    lists.major.push_back(b);
    if (is_continuous(cb)) lists.continuous.push_back(b);
    if (seen[b]) continue;
    seen[b] = 1;
    if (cb.continuous_size > 0) lists.derivatives.push_back(b);
    if (cb.rate >= 0 && cb.discrete_size > 0) lists.updates.push_back(b);
    if (is_continuous(cb) && cb.discrete_size > 0) lists.step_updates.push_back(b);
    if (is_continuous(cb) && cb.zero_crossing_count > 0) lists.crossings.push_back(b);
    if (cb.resets_state) lists.resets.push_back(b);
  }

  const InputsRead reads(model);
  // A solver stage computes the blocks with state or zero crossings (which read all their
  // inputs) and whatever they read. A continuous source that only a discrete block samples
  // is left to the major steps.
  auto has_dynamics = [&](int b) {
    const CompiledBlock& cb = model.blocks[b];
    return cb.continuous_size > 0 || cb.zero_crossing_count > 0;
  };
  std::vector<int> roots;
  for (int b : lists.continuous) {
    if (has_dynamics(b)) roots.push_back(b);
  }
  // An enable or trigger signal is a crossing function too (the executor's).
  for (const ConditionalSubsystem& e : model.conditional_subsystems) {
    if (e.signal.block >= 0) roots.push_back(e.signal.block);
  }
  // A DAE solver's residual holds every constraint, read by a derivative or not.
  if (integrates_algebraic_variables(model.solver)) {
    for (const AlgebraicLoop& loop : model.algebraic_loops) {
      if (loop.algebraic_offset >= 0)
        roots.insert(roots.end(), loop.blocks.begin(), loop.blocks.end());
    }
  }
  lists.minor = continuous_closure(model, reads, lists.continuous, roots, has_dynamics);
  // A major step without a hit computes what the stages need, what is logged or measured at
  // every step, blocks with modes or without outputs (they run for their effect), and
  // whatever those read. The rest (a reference that only a sample-and-hold reads) is read
  // only at hits, so it is computed only then.
  // A triggered subsystem's blocks run at whichever major step its trigger fires.
  roots = lists.minor;
  for (int b : lists.continuous) {
    const CompiledBlock& cb = model.blocks[b];
    const int g = cb.conditional_subsystem;
    const bool triggered = g >= 0 && model.conditional_subsystems[g].trigger.has_value();
    if (cb.mode_count > 0 || cb.discrete_size > 0 || cb.outputs.empty() || triggered) {
      roots.push_back(b);
    }
  }
  for (const LogColumn& column : model.logs) {
    if (column.rate == kContinuousRate) roots.push_back(column.block);
  }
  std::vector<int> measured;
  for (const CompiledMetric& metric : model.metrics) measured.push_back(metric.block);
  roots.insert(roots.end(), measured.begin(), measured.end());
  const auto reads_declared = [](int) { return false; };
  // A block updated at every major step reads its inputs there, with feedthrough or not.
  const auto updated_at_steps = [&](int b) { return model.blocks[b].discrete_size > 0; };
  lists.every_step = continuous_closure(model, reads, lists.continuous, roots, updated_at_steps);
  lists.measured = continuous_closure(model, reads, lists.continuous, measured, reads_declared);
  return lists;
}

enum class Calls { kOutputs, kOther };

// The calls of `blocks`. For outputs: without the blocks whose outputs are all states, and
// an algebraic loop's call where its first block is (it computes all of them).
std::vector<PlannedCall> calls_of(const CompiledModel& model, const std::vector<int>& blocks,
                                  Calls calls) {
  std::vector<PlannedCall> list;
  list.reserve(blocks.size());
  std::vector<char> loop_called(model.algebraic_loops.size(), 0);
  for (int b : blocks) {
    const int loop = model.loop_of_block.empty() ? -1 : model.loop_of_block[b];
    if (calls == Calls::kOutputs && loop >= 0) {
      if (!loop_called[loop]) {
        loop_called[loop] = 1;
        list.push_back({b, loop});
      }
      continue;
    }
    if (calls == Calls::kOther || model.blocks[b].computes_outputs) list.push_back({b, -1});
  }
  return list;
}

std::vector<int> rates_of(const CompiledModel& model, const std::vector<PlannedCall>& calls) {
  std::vector<int> rates;
  rates.reserve(calls.size());
  for (const PlannedCall& c : calls) rates.push_back(model.blocks[c.block].rate);
  return rates;
}

// One pass over the blocks serves a solver stage: each derivative call comes soon after the
// last output call it reads (its drivers' and its own), so a block's memory is read once per
// stage, not once for its outputs and again for its derivatives. Derivative calls that fall
// due close together are batched (at most kBatch output calls late), so that a small model's
// stage is one run of outputs and one of derivatives, as in two passes. The derivatives are
// those of the separate passes, bit for bit: each is a function of its block's inputs and
// state only.
void plan_stage(const CompiledModel& model, RunPlan& plan) {
  constexpr std::size_t kBatch = 32;
  const std::vector<PlannedCall>& minor = plan.minor;
  std::vector<int> position(model.blocks.size(), -1);  // of its output call, in `minor`
  for (std::size_t i = 0; i < minor.size(); ++i) {
    position[static_cast<std::size_t>(minor[i].block)] = static_cast<int>(i);
  }
  for (const AlgebraicLoop& loop : model.algebraic_loops) {  // one call computes them all
    int called = -1;
    for (int b : loop.blocks) called = std::max(called, position[static_cast<std::size_t>(b)]);
    for (int b : loop.blocks) position[static_cast<std::size_t>(b)] = called;
  }
  // due[i]: the derivative calls that may go once the first i minor calls are made.
  std::vector<std::vector<PlannedCall>> due(minor.size() + 1);
  for (const PlannedCall& d : plan.derivatives) {
    int last = position[static_cast<std::size_t>(d.block)];
    for (const PortRef& driver : model.blocks[d.block].drivers) {
      last = std::max(last, position[static_cast<std::size_t>(driver.block)]);
    }
    due[static_cast<std::size_t>(last + 1)].push_back(d);
  }
  std::vector<PlannedCall> waiting;
  std::size_t waiting_since = 0;
  for (std::size_t i = 0; i <= minor.size(); ++i) {
    if (waiting.empty()) waiting_since = i;
    waiting.insert(waiting.end(), due[i].begin(), due[i].end());
    if (!waiting.empty() && (i == minor.size() || i - waiting_since >= kBatch)) {
      if (plan.stage_runs.empty()) plan.stage_runs.push_back({0, 0});
      plan.stage.insert(plan.stage.end(), waiting.begin(), waiting.end());
      plan.stage_runs.back().derivatives += static_cast<int>(waiting.size());
      waiting.clear();
    }
    if (i == minor.size()) break;
    plan.stage.push_back(minor[i]);
    if (plan.stage_runs.empty() || plan.stage_runs.back().derivatives > 0) {
      plan.stage_runs.push_back({0, 0});
    }
    ++plan.stage_runs.back().outputs;
  }
}

// What changes between hits: the state's copy and the outputs computed at every step, as a
// few ranges covering it (the signals in a short gap were checked when computed, and
// checking them again costs less than a range more).
std::vector<SignalSlice> changing_between_hits(const CompiledModel& model,
                                               const std::vector<int>& every_step) {
  std::vector<SignalSlice> changing{{0, model.continuous_state_size}};
  for (int b : every_step) {
    for (const SignalSlice& s : model.blocks[b].outputs) changing.push_back(s);
  }
  std::sort(changing.begin(), changing.end(),
            [](const SignalSlice& a, const SignalSlice& b) { return a.offset < b.offset; });
  constexpr int kCheckedGap = 8;
  std::vector<SignalSlice> ranges;
  for (const SignalSlice& s : changing) {
    SignalSlice* last = ranges.empty() ? nullptr : &ranges.back();
    if (last != nullptr && s.offset - (last->offset + last->width) <= kCheckedGap) {
      last->width = std::max(last->width, s.offset + s.width - last->offset);
    } else {
      ranges.push_back(s);
    }
  }
  return ranges;
}

}  // namespace

RunPlan plan_run(const CompiledModel& model, const PlanOptions& options) {
  const BlockLists lists = block_lists(model);
  RunPlan plan;
  plan.constant = calls_of(model, lists.constant, Calls::kOutputs);
  plan.major = calls_of(model, lists.major, Calls::kOutputs);
  plan.major_rates = rates_of(model, plan.major);
  plan.continuous = calls_of(model, lists.continuous, Calls::kOutputs);
  plan.every_step = calls_of(model, lists.every_step, Calls::kOutputs);
  plan.minor = calls_of(model, lists.minor, Calls::kOutputs);
  plan.derivatives = calls_of(model, lists.derivatives, Calls::kOther);
  plan.updates = calls_of(model, lists.updates, Calls::kOther);
  plan.update_rates = rates_of(model, plan.updates);
  plan.step_updates = calls_of(model, lists.step_updates, Calls::kOther);
  plan.crossings = calls_of(model, lists.crossings, Calls::kOther);
  plan.resets = calls_of(model, lists.resets, Calls::kOther);
  plan.measured = calls_of(model, lists.measured, Calls::kOutputs);
  plan.changing_between_hits = changing_between_hits(model, lists.every_step);
  plan_stage(model, plan);
  plan_stage_parts(model, options.calls_per_part, plan);
  return plan;
}

}  // namespace blockflow::detail
