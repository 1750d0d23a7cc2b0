#include "plan/stage_parts.h"

#include <algorithm>

namespace blockflow::detail {
namespace {

template <typename Visit>
void for_each_element(SignalSlice s, Visit&& visit) {
  for (int e = s.offset; e < s.offset + s.width; ++e) visit(static_cast<std::size_t>(e));
}

// Sorted, touching ranges joined.
std::vector<StateRange> joined(std::vector<StateRange> ranges) {
  std::sort(ranges.begin(), ranges.end(),
            [](StateRange a, StateRange b) { return a.begin < b.begin; });
  std::vector<StateRange> out;
  for (const StateRange& r : ranges) {
    if (!out.empty() && out.back().end == r.begin) {
      out.back().end = r.end;
    } else {
      out.push_back(r);
    }
  }
  return out;
}

// What a solver stage's calls write and read, element by element of the signal buffer: a
// stage writes the minor outputs and, through the derivatives, the copies of the states at
// the buffer's start.
class StageAccess {
 public:
  StageAccess(const CompiledModel& model, const RunPlan& plan)
      : model_(model), plan_(plan), writer_(static_cast<std::size_t>(model.signal_size), -1) {
    derivative_.reserve(plan.stage.size());
    for (const StageRun& run : plan.stage_runs) {
      derivative_.insert(derivative_.end(), static_cast<std::size_t>(run.outputs), 0);
      derivative_.insert(derivative_.end(), static_cast<std::size_t>(run.derivatives), 1);
    }
    for (std::size_t c = 0; c < plan.stage.size(); ++c) {
      const CompiledBlock& b = block(c);
      const auto mark = [&](std::size_t e) { writer_[e] = static_cast<int>(c); };
      if (derivative_[c]) {
        for_each_element({b.continuous_offset, b.continuous_size}, mark);
        continue;
      }
      for (const SignalSlice& out : b.outputs) {
        if (out.offset >= model.continuous_state_size)
          for_each_element(out, mark);  // not a state's
      }
    }
  }

  const CompiledBlock& block(std::size_t c) const { return model_.blocks[plan_.stage[c].block]; }
  bool derivative(std::size_t c) const { return derivative_[c] != 0; }
  // The call writing element e at a stage, or -1: held at every stage.
  int writer(std::size_t e) const { return writer_[e]; }
  // The elements call c reads: its inputs and its block's states.
  template <typename Visit>
  void for_each_read(std::size_t c, Visit&& visit) const {
    const CompiledBlock& b = block(c);
    for (const SignalSlice& in : b.inputs) for_each_element(in, visit);
    for_each_element({b.continuous_offset, b.continuous_size}, visit);
  }

  // Where parts may begin, at least `part_calls` calls apart (the last part at least half
  // that): only where no call before the cut reads what a call after it writes. So a
  // feedback loop, whose integrator is read before its derivatives are called, stays in one
  // part, and so does a block whose outputs read its own state.
  std::vector<std::size_t> cuts(std::size_t part_calls) const {
    const std::size_t calls = plan_.stage.size();
    // A difference array of the intervals (reader, writer]: its sum up to q counts the
    // reads a cut before call q would separate from their writes.
    std::vector<int> covering(calls + 1, 0);
    for (std::size_t c = 0; c < calls; ++c) {
      for_each_read(c, [&](std::size_t e) {
        if (writer_[e] > static_cast<int>(c)) {
          ++covering[c + 1];
          --covering[static_cast<std::size_t>(writer_[e]) + 1];
        }
      });
    }
    std::vector<std::size_t> cuts;
    int across = covering[0];
    for (std::size_t c = 1, last = 0; c < calls; ++c) {
      across += covering[c];
      if (across == 0 && c - last >= part_calls && calls - c >= part_calls / 2) {
        cuts.push_back(c);
        last = c;
      }
    }
    return cuts;
  }

 private:
  const CompiledModel& model_;
  const RunPlan& plan_;
  std::vector<char> derivative_;  // per stage call
  std::vector<int> writer_;
};

}  // namespace

void plan_stage_parts(const CompiledModel& model, int calls_per_part, RunPlan& plan) {
  plan.parts.clear();
  plan.shared_signals = 0;
  const std::size_t calls = plan.stage.size();
  if (calls_per_part <= 0 || calls < 2 * static_cast<std::size_t>(calls_per_part)) return;
  // A loop's call, or a block called once per output, writes what the parts' bookkeeping
  // attributes to one call of one block: such models are integrated whole.
  if (!model.algebraic_loops.empty() || model.execution_order.size() != model.blocks.size()) {
    return;
  }
  const StageAccess access(model, plan);
  std::vector<std::size_t> cuts = access.cuts(static_cast<std::size_t>(calls_per_part));
  if (cuts.empty()) return;
  cuts.push_back(calls);
  // The runs again, split at the cuts: the calls' order, and so a whole stage, is unchanged.
  std::vector<StageRun>& runs = plan.stage_runs;
  runs.clear();
  // A part's states are those of its derivative calls: every block with states has one
  // (RunPlan::derivatives), so the parts cover the state once.
  std::vector<int> part_of_call(calls);
  for (std::size_t c = 0, p = 0; p < cuts.size(); ++p) {
    StagePart part;
    part.first_call = c;
    part.first_run = runs.size();
    for (; c < cuts[p]; ++c) {
      part_of_call[c] = static_cast<int>(p);
      if (c == part.first_call || (!access.derivative(c) && runs.back().derivatives > 0)) {
        runs.push_back({0, 0});
      }
      if (!access.derivative(c)) {
        ++runs.back().outputs;
        continue;
      }
      ++runs.back().derivatives;
      const CompiledBlock& b = access.block(c);
      part.states.push_back({b.continuous_offset, b.continuous_offset + b.continuous_size});
    }
    part.end_run = runs.size();
    part.states = joined(std::move(part.states));
    plan.parts.push_back(std::move(part));
  }
  // The shared signals: each saved by its writer once, restored by each later reader once.
  std::vector<int> slot(static_cast<std::size_t>(model.signal_size), -1);
  std::vector<int> restored_by(slot.size(), -1);
  for (std::size_t c = 0; c < calls; ++c) {
    const int reader = part_of_call[c];
    access.for_each_read(c, [&](std::size_t e) {
      if (access.writer(e) < 0) return;
      const int from = part_of_call[static_cast<std::size_t>(access.writer(e))];
      if (from == reader || restored_by[e] == reader) return;
      if (slot[e] < 0) {
        slot[e] = plan.shared_signals++;
        plan.parts[static_cast<std::size_t>(from)].saves.push_back({static_cast<int>(e), slot[e]});
      }
      restored_by[e] = reader;
      plan.parts[static_cast<std::size_t>(reader)].restores.push_back(
          {static_cast<int>(e), slot[e]});
    });
  }
}

}  // namespace blockflow::detail
