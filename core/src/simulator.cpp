#include "blockflow/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "algebraic_loop_solver.h"
#include "blockflow/detail/context_layout.h"
#include "blockflow/error.h"

namespace blockflow {
namespace {

// 0 when all n values are finite, else NaN: v - v is 0 for a finite v and NaN for an
// infinite or NaN one, and a sum of them needs no branch per value. Four sums, so that a long
// range does not wait on one chain of additions.
double finite_sum(const double* v, std::size_t n) {
  double sum[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    for (std::size_t j = 0; j < 4; ++j) sum[j] += v[i + j] - v[i + j];
  }
  for (; i < n; ++i) sum[0] += v[i] - v[i];
  return (sum[0] + sum[1]) + (sum[2] + sum[3]);
}

// A non-finite value in a message.
const char* non_finite_name(double v) {
  return std::isnan(v) ? "NaN" : v > 0 ? "+Inf" : "-Inf";
}

// A time in a message: every digit, so the user can restart or plot exactly there.
std::string time_text(double t) {
  std::ostringstream text;
  text.precision(17);
  text << t;
  return text.str();
}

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

// The signals in `slices`, sorted and merged: touching ones, and those apart by a short gap
// with no stale element in it (`stale_before[e]`: how many elements before e are stale), in
// which a finiteness check costs less than another range.
std::vector<SignalSlice> checked_ranges(std::vector<SignalSlice> slices,
                                        const std::vector<int>& stale_before) {
  constexpr int kCheckedGap = 8;
  std::sort(slices.begin(), slices.end(),
            [](const SignalSlice& a, const SignalSlice& b) { return a.offset < b.offset; });
  std::vector<SignalSlice> out;
  for (const SignalSlice& s : slices) {
    if (s.width <= 0) continue;
    if (!out.empty()) {
      SignalSlice& last = out.back();
      const int end = last.offset + last.width;
      if (s.offset <= end ||
          (s.offset - end <= kCheckedGap && stale_before[s.offset] == stale_before[end])) {
        last.width = std::max(end, s.offset + s.width) - last.offset;
        continue;
      }
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace

// What a solver stage's calls write and read, element by element of the signal buffer: a
// stage writes the minor outputs and, through the derivatives, the copies of the states at
// the buffer's start (see Simulation::schedule_parts).
class Simulation::StageAccess {
 public:
  // `stage_blocks`, `derivative`: per stage call, its block and whether it is for its
  // derivatives.
  StageAccess(const CompiledModel& model, const std::vector<int>& stage_blocks,
              std::vector<char> derivative)
      : model_(model),
        blocks_(stage_blocks),
        derivative_(std::move(derivative)),
        writer_(static_cast<std::size_t>(model.signal_size), -1) {
    for (std::size_t c = 0; c < blocks_.size(); ++c) {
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

  int block_index(std::size_t c) const { return blocks_[c]; }
  const CompiledBlock& block(std::size_t c) const {
    return model_.blocks[static_cast<std::size_t>(blocks_[c])];
  }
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

  // Per element and block, the parts that write, read and call (see StageUse).
  StageUse use(const std::vector<int>& part_of_call) const;

  // Where parts may begin, at least `part_calls` calls apart (the last part at least half
  // that): only where no call before the cut reads what a call after it writes. So a
  // feedback loop, whose integrator is read before its derivatives are called, stays in one
  // part, and so does a block whose outputs read its own state.
  std::vector<std::size_t> cuts(std::size_t part_calls) const {
    const std::size_t calls = blocks_.size();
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
  const std::vector<int>& blocks_;
  std::vector<char> derivative_;
  std::vector<int> writer_;
};

// The continuous part as the solver sees it: at each stage, the continuous blocks' outputs
// and then the derivatives of the blocks with continuous state.
class Simulation::Continuous final : public OdeSystem {
 public:
  explicit Continuous(Simulation& simulation) : s_(simulation) {}
  int size() const override { return s_.model_.continuous_state_size; }
  // The signal buffer's copy of the state: a stage built there needs no copy.
  double* stage_state() override { return s_.signals_.data(); }
  void derivatives(double t, const double* x, double* dx, bool outputs_current) override {
    // Blocks read the state through the view initialize() writes through; at a stage they
    // can only read it (Context::continuous_state is const).
    double* state = const_cast<double*>(x);
    // One evaluation for the stage's outputs and its derivatives (the solver's innermost
    // loop: a call less and five stores less per stage).
    s_.begin_evaluation(t, state, dx, outputs_current);
    if (outputs_current) {
      s_.call_each(s_.derivative_calls_, &Block::derivatives);
      return;
    }
    s_.place_state(x);
    if (s_.hold_mode_) [[unlikely]] {
      s_.call_each(s_.minor_calls_, &Block::output);
      watch_stage();
      s_.call_each(s_.derivative_calls_, &Block::derivatives);
      return;
    }
    s_.call_stage();
  }

  // After the Simulation has cut its stage into parts.
  void count_parts() { set_part_count(s_.stage_parts()); }
  std::span<const StateRange> part_states(int p) const override {
    return s_.parts_[static_cast<std::size_t>(p)].states;
  }
  void part_derivatives(int p, int stage, double t, const double* x, double* dx,
                        bool outputs_current) override {
    s_.begin_evaluation(t, const_cast<double*>(x), dx, outputs_current);
    s_.call_part(s_.parts_[static_cast<std::size_t>(p)], stage, outputs_current);
  }

 private:
  // Out of the solver's innermost loop: a stage of an error-controlled solver that
  // locates zero crossings also looks for a sign change.
  [[gnu::noinline]] void watch_stage() {
    const detail::Evaluation stage = s_.evaluation_;
    s_.watch_stage(stage.time, stage.state);
    s_.evaluation_ = stage;
  }

  Simulation& s_;
};

Simulation::Simulation(const CompiledModel& model, const SimulationOptions& options)
    : model_(model),
      signals_(static_cast<std::size_t>(model.signal_size), 0.0),
      continuous_state_(static_cast<std::size_t>(model.continuous_state_size), 0.0),
      discrete_state_(static_cast<std::size_t>(model.discrete_state_size), 0.0),
      modes_(static_cast<std::size_t>(model.mode_count), 0.0),
      scratch_(static_cast<std::size_t>(model.scratch_size), 0.0),
      hit_(model.rates.size(), 0),
      continuous_(std::make_unique<Continuous>(*this)) {
  // Every block's ports side by side, so that the Contexts can point into one array (laid
  // out by detail::place, after the empty slices of the blocks without states).
  using detail::kSharedStateSlices;
  std::size_t ports = kSharedStateSlices;
  for (const CompiledBlock& b : model.blocks) {
    ports += b.inputs.size() + b.outputs.size() + kSharedStateSlices;
  }
  ports_.reserve(ports);
  ports_.resize(kSharedStateSlices);
  std::vector<detail::Placement> placed;
  placed.reserve(model.blocks.size());
  for (const CompiledBlock& b : model.blocks) {
    placed.push_back(detail::place(ports_, b.inputs, b.outputs,
                                   {{b.continuous_offset, b.continuous_size},
                                    {b.discrete_offset, b.discrete_size},
                                    {b.mode_offset, b.mode_count},
                                    {b.scratch_offset, b.scratch_size}}));
  }
  evaluation_.signals = signals_.data();
  evaluation_.discrete_state = discrete_state_.data();
  evaluation_.modes = modes_.data();
  evaluation_.scratch = scratch_.data();
  calls_.reserve(model.blocks.size());
  for (std::size_t i = 0; i < model.blocks.size(); ++i) {
    calls_.push_back({model.blocks[i].block.get(),
                      detail::ContextAccess::context(ports_.data(), placed[i], &evaluation_)});
  }
  for (const AlgebraicLoop& loop : model.algebraic_loops) {
    std::vector<detail::AlgebraicLoopSolver::Member> members;
    for (int b : loop.blocks) members.push_back({calls_[b].block, calls_[b].context});
    loop_solvers_.push_back(std::make_unique<detail::AlgebraicLoopSolver>(
        model, loop, std::move(members), signals_.data(), &calling_block_));
    loop_calls_.push_back({loop_solvers_.back().get(), calls_[loop.blocks.front()].context});
  }
  constant_calls_ = schedule(model.constant_blocks, Calls::kOutputs);
  std::vector<int> major;
  major_calls_ = schedule(model.major_blocks, Calls::kOutputs, &major);
  for (int b : major) major_rates_.push_back(model.blocks[b].rate);
  continuous_calls_ = schedule(model.continuous_blocks, Calls::kOutputs);
  every_step_calls_ = schedule(model.every_step_blocks, Calls::kOutputs);
  std::vector<int> minor;
  minor_calls_ = schedule(model.minor_blocks, Calls::kOutputs, &minor);
  derivative_calls_ = schedule(model.derivative_blocks, Calls::kOther);
  update_calls_ = schedule(model.update_blocks, Calls::kOther);
  for (int b : model.update_blocks) update_rates_.push_back(model.blocks[b].rate);
  crossing_calls_ = schedule(model.crossing_blocks, Calls::kOther);
  // What changes between hits (the state's copy, and the outputs computed at every step),
  // as a few ranges covering it: the signals in a short gap were checked when computed,
  // and checking them again costs less than a range more.
  std::vector<SignalSlice> changing{{0, model.continuous_state_size}};
  for (int b : model.every_step_blocks) {
    for (const SignalSlice& s : model.blocks[b].outputs) changing.push_back(s);
  }
  std::sort(changing.begin(), changing.end(),
            [](const SignalSlice& a, const SignalSlice& b) { return a.offset < b.offset; });
  constexpr int kCheckedGap = 8;
  for (const SignalSlice& s : changing) {
    SignalSlice* last = every_step_outputs_.empty() ? nullptr : &every_step_outputs_.back();
    if (last != nullptr && s.offset - (last->offset + last->width) <= kCheckedGap) {
      last->width = std::max(last->width, s.offset + s.width - last->offset);
    } else {
      every_step_outputs_.push_back(s);
    }
  }
  schedule_parts(schedule_stage(minor), options.calls_per_part);
  continuous_->count_parts();
  for (const LogColumn& column : model.logs) logs_every_step_ |= column.rate == kContinuousRate;
  for (const CompiledMetric& m : model.metrics) metrics_every_step_ |= !m.spec.held;
  metric_calls_ = schedule(model.metric_blocks, Calls::kOutputs);
  const std::size_t crossings = static_cast<std::size_t>(model.zero_crossing_size);
  crossings_start_.resize(crossings);
  crossings_end_.resize(crossings);
  crossings_trial_.resize(crossings);
  crossings_lo_.resize(crossings);
  crossings_hi_.resize(crossings);
  interpolated_.resize(continuous_state_.size());
  captured_.resize(model.logs.size() + model.metrics.size());
  major_hit_.resize(model.rates.size());
}

Simulation::~Simulation() = default;

Simulation::Schedule Simulation::schedule(const std::vector<int>& blocks, Calls calls,
                                          std::vector<int>* chosen) const {
  Schedule schedule;
  schedule.reserve(blocks.size());
  std::vector<char> loop_called(loop_calls_.size(), 0);
  for (int b : blocks) {
    const int loop = model_.loop_of_block.empty() ? -1 : model_.loop_of_block[b];
    if (calls == Calls::kOutputs && loop >= 0) {
      // The loop's call, where its first block is: it computes all of them.
      if (!loop_called[loop]) {
        loop_called[loop] = 1;
        schedule.push_back(loop_calls_[loop]);
        if (chosen != nullptr) chosen->push_back(b);
      }
      continue;
    }
    if (calls == Calls::kOther || model_.blocks[b].computes_outputs) {
      schedule.push_back(calls_[b]);
      if (chosen != nullptr) chosen->push_back(b);
    }
  }
  return schedule;
}

// One pass over the blocks serves a solver stage: each derivative call comes soon after the
// last output call it reads (its drivers' and its own), so a block's memory is read once per
// stage, not once for its outputs and again for its derivatives. Derivative calls that fall
// due close together are batched (at most kBatch output calls late), so that a small model's
// stage is one run of outputs and one of derivatives, as in two passes. The derivatives are
// those of the separate passes, bit for bit: each is a function of its block's inputs and
// state only.
std::vector<int> Simulation::schedule_stage(const std::vector<int>& minor_blocks) {
  constexpr std::size_t kBatch = 32;
  std::vector<int> position(model_.blocks.size(), -1);  // in minor_calls_
  for (std::size_t i = 0; i < minor_blocks.size(); ++i) {
    position[static_cast<std::size_t>(minor_blocks[i])] = static_cast<int>(i);
  }
  for (const AlgebraicLoop& loop : model_.algebraic_loops) {  // one call computes them all
    int called = -1;
    for (int b : loop.blocks) called = std::max(called, position[static_cast<std::size_t>(b)]);
    for (int b : loop.blocks) position[static_cast<std::size_t>(b)] = called;
  }
  // due[i]: the derivative calls that may go once the first i minor calls are made.
  std::vector<std::vector<int>> due(minor_calls_.size() + 1);
  for (int b : model_.derivative_blocks) {
    int last = position[static_cast<std::size_t>(b)];
    for (const PortRef& driver : model_.blocks[b].drivers) {
      last = std::max(last, position[static_cast<std::size_t>(driver.block)]);
    }
    due[static_cast<std::size_t>(last + 1)].push_back(b);
  }
  stage_calls_.clear();
  stage_runs_.clear();
  std::vector<int> stage_blocks;
  std::vector<int> waiting;
  std::size_t waiting_since = 0;
  for (std::size_t i = 0; i <= minor_calls_.size(); ++i) {
    if (waiting.empty()) waiting_since = i;
    waiting.insert(waiting.end(), due[i].begin(), due[i].end());
    if (!waiting.empty() && (i == minor_calls_.size() || i - waiting_since >= kBatch)) {
      if (stage_runs_.empty()) stage_runs_.push_back({0, 0});
      for (int b : waiting) stage_calls_.push_back(calls_[static_cast<std::size_t>(b)]);
      stage_blocks.insert(stage_blocks.end(), waiting.begin(), waiting.end());
      stage_runs_.back().derivatives += static_cast<int>(waiting.size());
      waiting.clear();
    }
    if (i == minor_calls_.size()) break;
    stage_calls_.push_back(minor_calls_[i]);
    stage_blocks.push_back(minor_blocks[i]);
    if (stage_runs_.empty() || stage_runs_.back().derivatives > 0) stage_runs_.push_back({0, 0});
    ++stage_runs_.back().outputs;
  }
  return stage_blocks;
}

void Simulation::schedule_parts(const std::vector<int>& stage_blocks, int calls_per_part) {
  parts_.clear();
  const std::size_t calls = stage_calls_.size();
  if (calls_per_part <= 0 || calls < 2 * static_cast<std::size_t>(calls_per_part)) return;
  // A loop's call, or a block called once per output, writes what the parts' bookkeeping
  // attributes to one call of one block: such models are integrated whole.
  if (!model_.algebraic_loops.empty() || model_.execution_order.size() != model_.blocks.size()) {
    return;
  }
  std::vector<char> derivative(calls, 0);
  for (std::size_t c = 0; const StageRun& run : stage_runs_) {
    c += static_cast<std::size_t>(run.outputs);
    for (int d = 0; d < run.derivatives; ++d) derivative[c++] = 1;
  }
  const StageAccess access(model_, stage_blocks, std::move(derivative));
  std::vector<std::size_t> cuts = access.cuts(static_cast<std::size_t>(calls_per_part));
  if (cuts.empty()) return;
  cuts.push_back(calls);
  // The runs again, split at the cuts: the calls' order, and so a whole stage, is unchanged.
  stage_runs_.clear();
  // A part's states are those of its derivative calls: every block with states has one
  // (CompiledModel::derivative_blocks), so the parts cover the state once.
  std::vector<int> part_of_call(calls);
  for (std::size_t c = 0, p = 0; p < cuts.size(); ++p) {
    StagePart part;
    part.first_call = c;
    part.first_run = stage_runs_.size();
    for (; c < cuts[p]; ++c) {
      part_of_call[c] = static_cast<int>(p);
      if (c == part.first_call || (!access.derivative(c) && stage_runs_.back().derivatives > 0)) {
        stage_runs_.push_back({0, 0});
      }
      if (!access.derivative(c)) {
        ++stage_runs_.back().outputs;
        continue;
      }
      ++stage_runs_.back().derivatives;
      const CompiledBlock& b = access.block(c);
      part.states.push_back({b.continuous_offset, b.continuous_offset + b.continuous_size});
    }
    part.end_run = stage_runs_.size();
    part.states = joined(std::move(part.states));
    parts_.push_back(std::move(part));
  }
  // The shared signals: each saved by its writer once, restored by each later reader once.
  std::vector<int> slot(static_cast<std::size_t>(model_.signal_size), -1);
  std::vector<int> restored_by(slot.size(), -1);
  shared_signals_ = 0;
  for (std::size_t c = 0; c < calls; ++c) {
    const int reader = part_of_call[c];
    access.for_each_read(c, [&](std::size_t e) {
      if (access.writer(e) < 0) return;
      const int from = part_of_call[static_cast<std::size_t>(access.writer(e))];
      if (from == reader || restored_by[e] == reader) return;
      if (slot[e] < 0) {
        slot[e] = shared_signals_++;
        parts_[static_cast<std::size_t>(from)].saves.push_back({static_cast<int>(e), slot[e]});
      }
      restored_by[e] = reader;
      parts_[static_cast<std::size_t>(reader)].restores.push_back({static_cast<int>(e), slot[e]});
    });
  }
  schedule_major_steps(access, part_of_call);
  part_values_.clear();
}

// What a part needs to know of the stage's calls for a major step in parts: per element of
// the signal buffer, the part whose stage call writes it (its output, or its state's copy)
// and the parts whose stage calls read it; per block, whether a stage calls it for its
// outputs, and the parts that call it.
struct Simulation::StageUse {
  static constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<int> writer_part;   // -1: no stage call writes it
  std::vector<char> state_copy;   // written as a state's copy (by a derivative call)
  std::vector<int> stale_before;  // elements before e written by a stage's output calls
  std::vector<int> first_reader, last_reader;  // kNone and -1: none reads it
  std::vector<char> stage_output;
  std::vector<int> first_part, last_part;
  // Left in the buffer by the last stage, until the part's first stage computes it.
  bool stale(std::size_t e) const { return stale_before[e + 1] != stale_before[e]; }
};

Simulation::StageUse Simulation::StageAccess::use(const std::vector<int>& part_of_call) const {
  const std::size_t elements = writer_.size(), blocks = model_.blocks.size();
  StageUse use;
  use.writer_part.assign(elements, -1);
  use.state_copy.assign(elements, 0);
  use.stale_before.assign(elements + 1, 0);
  for (std::size_t e = 0; e < elements; ++e) {
    const int w = writer_[e];
    if (w >= 0) {
      use.writer_part[e] = part_of_call[static_cast<std::size_t>(w)];
      use.state_copy[e] = derivative_[static_cast<std::size_t>(w)];
    }
    use.stale_before[e + 1] = use.stale_before[e] + (w >= 0 && !use.state_copy[e]);
  }
  use.first_reader.assign(elements, StageUse::kNone);
  use.last_reader.assign(elements, -1);
  use.stage_output.assign(blocks, 0);
  use.first_part.assign(blocks, StageUse::kNone);
  use.last_part.assign(blocks, -1);
  for (std::size_t c = 0; c < blocks_.size(); ++c) {
    const int p = part_of_call[c];
    const auto b = static_cast<std::size_t>(blocks_[c]);
    if (!derivative(c)) use.stage_output[b] = 1;
    use.first_part[b] = std::min(use.first_part[b], p);
    use.last_part[b] = std::max(use.last_part[b], p);
    for_each_read(c, [&](std::size_t e) {
      use.first_reader[e] = std::min(use.first_reader[e], p);
      use.last_reader[e] = std::max(use.last_reader[e], p);
    });
  }
  return use;
}

namespace {

template <typename Visit>
void for_each_feedthrough_driver(const CompiledBlock& b, Visit&& visit) {
  for (std::size_t i = 0; i < b.drivers.size(); ++i) {
    if (b.block->inputs()[i].feedthrough == Feedthrough::kDirect) visit(b.drivers[i].block, i);
  }
}

}  // namespace

// A major step in parts (see call_part). Its outputs that a stage computes too are computed
// at the step's first stage, in their part, where the stages have them in the cache anyway;
// so are the hit's outputs of a discrete block that only stages read and that reads nothing
// a stage computes (a delay), in the part of its first reader. Before the step, the major
// step computes the rest: the other blocks, and the stage's blocks they read with direct
// feedthrough. The stage's outputs left in the buffer are stale until their part's first
// stage; each part checks and captures what it computes.
void Simulation::schedule_major_steps(const StageAccess& access,
                                      const std::vector<int>& part_of_call) {
  parts_take_major_steps_ = false;
  part_hit_calls_.clear();
  part_hit_rates_.clear();
  const StageUse use = access.use(part_of_call);
  const std::size_t blocks = model_.blocks.size(), parts = parts_.size();
  const std::size_t elements = static_cast<std::size_t>(model_.signal_size);
  // The blocks of `major` (in order) not called by a stage for their outputs, and those
  // that they read with feedthrough.
  const auto rest = [&](const std::vector<int>& major) {
    std::vector<char> kept(blocks, 0);
    std::vector<int> work;
    for (int b : major) {
      if (!use.stage_output[static_cast<std::size_t>(b)]) {
        kept[static_cast<std::size_t>(b)] = 1;
        work.push_back(b);
      }
    }
    while (!work.empty()) {
      const int b = work.back();
      work.pop_back();
      for_each_feedthrough_driver(model_.blocks[static_cast<std::size_t>(b)],
                                  [&](int d, std::size_t) {
                                    if (!kept[static_cast<std::size_t>(d)]) {
                                      kept[static_cast<std::size_t>(d)] = 1;
                                      work.push_back(d);
                                    }
                                  });
    }
    std::vector<int> chosen;
    for (int b : major) {
      if (kept[static_cast<std::size_t>(b)] &&
          model_.blocks[static_cast<std::size_t>(b)].computes_outputs)
        chosen.push_back(b);
    }
    return chosen;
  };
  const std::vector<int> hit_rest = rest(model_.major_blocks);
  between_hits_rest_calls_ = schedule(rest(model_.every_step_blocks), Calls::kOutputs);
  std::vector<int> position(blocks, 0);  // in execution order
  for (std::size_t i = 0; i < model_.execution_order.size(); ++i) {
    position[static_cast<std::size_t>(model_.execution_order[i])] = static_cast<int>(i);
  }
  const std::vector<int> moved_to = delays_into_parts(use, hit_rest, position);
  std::vector<int> hit_rest_kept;
  for (int b : hit_rest) {
    if (moved_to[static_cast<std::size_t>(b)] < 0) hit_rest_kept.push_back(b);
  }
  hit_rest_calls_ = schedule(hit_rest_kept, Calls::kOutputs);
  hit_rest_rates_.clear();
  for (int b : hit_rest_kept) {
    hit_rest_rates_.push_back(model_.blocks[static_cast<std::size_t>(b)].rate);
  }

  // Each part's calls at the major step: the delays' (in part_hit_calls_), then its stage
  // output calls'; what they write, checked; their blocks in execution order, for a fault.
  std::vector<int> computed_in(elements, -1);  // the part computing it, or -1: before
  for (std::size_t e = 0; e < elements; ++e) {
    if (use.stale(e)) computed_in[e] = use.writer_part[e];
  }
  std::vector<std::vector<int>> moved(parts);  // in execution order
  for (int b : model_.execution_order) {
    const int p = moved_to[static_cast<std::size_t>(b)];
    if (p >= 0) moved[static_cast<std::size_t>(p)].push_back(b);
  }
  std::vector<std::vector<SignalSlice>> written(parts);
  for (std::size_t p = 0; p < parts; ++p) {
    StagePart& part = parts_[p];
    part.first_hit_call = part_hit_calls_.size();
    for (int b : moved[p]) {
      part_hit_calls_.push_back(calls_[static_cast<std::size_t>(b)]);
      part_hit_rates_.push_back(model_.blocks[static_cast<std::size_t>(b)].rate);
      part.blocks.push_back(b);
      for (const SignalSlice& out : model_.blocks[static_cast<std::size_t>(b)].outputs) {
        written[p].push_back(out);
        for_each_element(out, [&](std::size_t e) { computed_in[e] = static_cast<int>(p); });
      }
    }
    part.end_hit_call = part_hit_calls_.size();
  }
  for (std::size_t c = 0; c < stage_calls_.size(); ++c) {
    if (access.derivative(c)) continue;
    const auto p = static_cast<std::size_t>(part_of_call[c]);
    parts_[p].blocks.push_back(access.block_index(c));
    for (const SignalSlice& out : access.block(c).outputs) written[p].push_back(out);
  }
  for (std::size_t p = 0; p < parts; ++p) {
    std::sort(parts_[p].blocks.begin(), parts_[p].blocks.end(), [&](int a, int b) {
      return position[static_cast<std::size_t>(a)] < position[static_cast<std::size_t>(b)];
    });
    parts_[p].outputs = checked_ranges(std::move(written[p]), use.stale_before);
  }

  // Checked before the step: at a hit every signal but those computed in the parts (a
  // delay's output still holds its last hit's, checked then), between hits what changes
  // between hits but those.
  std::vector<SignalSlice> fresh, changing;
  for (std::size_t e = 0; e < elements; ++e) {
    if (!use.stale(e)) fresh.push_back({static_cast<int>(e), 1});
  }
  for (const SignalSlice& s : every_step_outputs_) {
    for_each_element(s, [&](std::size_t e) {
      if (!use.stale(e)) changing.push_back({static_cast<int>(e), 1});
    });
  }
  hit_rest_checked_ = checked_ranges(std::move(fresh), use.stale_before);
  between_hits_rest_checked_ = checked_ranges(std::move(changing), use.stale_before);
  // The logged and measured signals: captured where they are computed.
  rest_captures_.clear();
  const auto capture = [&](int offset, int slot) {
    const int p = computed_in[static_cast<std::size_t>(offset)];
    (p < 0 ? rest_captures_ : parts_[static_cast<std::size_t>(p)].captures)
        .push_back({offset, slot});
  };
  for (std::size_t i = 0; i < model_.logs.size(); ++i) {
    capture(model_.logs[i].offset, static_cast<int>(i));
  }
  for (std::size_t i = 0; i < model_.metrics.size(); ++i) {
    capture(model_.metrics[i].offset, static_cast<int>(model_.logs.size() + i));
  }
  parts_take_major_steps_ = place_updates(use, moved_to, computed_in);
}

// The discrete blocks of the hit's rest that go into a part (their part, or -1): read by
// no block of the rest, read by a stage, reading nothing a stage computes (a state's copy
// only of that part or a later one, still the step's start there) and, in execution
// order, between the parts before and after theirs, so that a part's fault is still the
// first in that order.
std::vector<int> Simulation::delays_into_parts(const StageUse& use,
                                               const std::vector<int>& hit_rest,
                                               const std::vector<int>& position) const {
  constexpr int kNone = StageUse::kNone;
  const std::size_t blocks = model_.blocks.size(), parts = parts_.size();
  std::vector<int> earliest(parts, kNone), latest(parts, -1);  // of the stage output blocks
  for (std::size_t b = 0; b < blocks; ++b) {
    if (!use.stage_output[b]) continue;
    for (int p = use.first_part[b]; p <= use.last_part[b]; ++p) {
      earliest[static_cast<std::size_t>(p)] =
          std::min(earliest[static_cast<std::size_t>(p)], position[b]);
      latest[static_cast<std::size_t>(p)] =
          std::max(latest[static_cast<std::size_t>(p)], position[b]);
    }
  }
  std::vector<int> latest_before(parts, -1), earliest_after(parts, kNone);
  for (std::size_t p = 1; p < parts; ++p) {
    latest_before[p] = std::max(latest_before[p - 1], latest[p - 1]);
  }
  for (std::size_t p = parts - 1; p-- > 0;) {
    earliest_after[p] = std::min(earliest_after[p + 1], earliest[p + 1]);
  }
  std::vector<char> read_by_rest(blocks, 0);
  for (int b : hit_rest) {
    for_each_feedthrough_driver(
        model_.blocks[static_cast<std::size_t>(b)],
        [&](int d, std::size_t) { read_by_rest[static_cast<std::size_t>(d)] = 1; });
  }
  std::vector<int> moved_to(blocks, -1);
  for (int b : hit_rest) {
    const auto i = static_cast<std::size_t>(b);
    const CompiledBlock& cb = model_.blocks[i];
    if (cb.rate < 0 || read_by_rest[i] || use.stage_output[i]) continue;
    int p = kNone;
    for (const SignalSlice& out : cb.outputs) {
      for_each_element(out, [&](std::size_t e) { p = std::min(p, use.first_reader[e]); });
    }
    if (p == kNone) continue;
    const auto part = static_cast<std::size_t>(p);
    if (position[i] <= latest_before[part] || position[i] >= earliest_after[part]) continue;
    bool fresh = true;
    for_each_feedthrough_driver(cb, [&](int, std::size_t port) {
      for_each_element(cb.inputs[port], [&](std::size_t e) {
        if (use.writer_part[e] >= 0 && (!use.state_copy[e] || use.writer_part[e] < p))
          fresh = false;
      });
    });
    if (fresh) moved_to[i] = p;
  }
  return moved_to;
}

// Each of the hit's updates goes to the part that computes what it reads, reads what it
// could write (its outputs) and calls its block, after that part's outputs: it sees the
// hit's values there and comes before every stage call that would see it. It may read a
// state of that part or a later one (still the step's start). False if an update would
// need two parts, or an earlier part's state: the major steps are then taken whole.
bool Simulation::place_updates(const StageUse& use, const std::vector<int>& moved_to,
                               const std::vector<int>& computed_in) {
  constexpr int kNone = StageUse::kNone;
  for (StagePart& p : parts_) p.updates.clear();
  for (std::size_t u = 0; u < model_.update_blocks.size(); ++u) {
    const auto ub = static_cast<std::size_t>(model_.update_blocks[u]);
    const CompiledBlock& b = model_.blocks[ub];
    int lo = std::min(use.first_part[ub], moved_to[ub] < 0 ? kNone : moved_to[ub]);
    int hi = std::max(use.last_part[ub], moved_to[ub]);
    int last_state_part = kNone;  // the last part whose states it may read
    for (const SignalSlice& in : b.inputs) {
      for_each_element(in, [&](std::size_t e) {
        if (use.writer_part[e] >= 0 && use.state_copy[e]) {
          last_state_part = std::min(last_state_part, use.writer_part[e]);
        } else if (computed_in[e] >= 0) {
          lo = std::min(lo, computed_in[e]);
          hi = std::max(hi, computed_in[e]);
        }
      });
    }
    for (const SignalSlice& out : b.outputs) {
      for_each_element(out, [&](std::size_t e) {
        lo = std::min(lo, use.first_reader[e]);
        hi = std::max(hi, use.last_reader[e]);
      });
    }
    const int part = hi < 0 ? 0 : lo;
    if ((hi >= 0 && lo != hi) || part > last_state_part) {
      for (StagePart& p : parts_) p.updates.clear();
      return false;
    }
    parts_[static_cast<std::size_t>(part)].updates.push_back(static_cast<int>(u));
  }
  return true;
}

void Simulation::call_part(const StagePart& part, int stage, bool outputs_current) {
  const std::size_t values = static_cast<std::size_t>(stage + 1) * shared_signals_;
  if (part_values_.size() < values) part_values_.resize(values);  // at the first step only
  double* saved = part_values_.data() + static_cast<std::size_t>(stage) * shared_signals_;
  double* signals = signals_.data();
  for (const SharedSignal& s : part.restores) signals[s.offset] = saved[s.slot];
  if (stage == 0 && major_due_) {
    major_step_in_part(part);
  } else {
    call_runs(part.first_call, part.first_run, part.end_run, !outputs_current);
  }
  for (const SharedSignal& s : part.saves) saved[s.slot] = signals[s.offset];
}

void Simulation::major_step_in_part(const StagePart& part) {
  // The evaluation is the major step's: its time and state, major_step set.
  for (std::size_t c = part.first_hit_call; c < part.end_hit_call; ++c) {
    if (major_hit_[static_cast<std::size_t>(part_hit_rates_[c])])
      call(part_hit_calls_[c], &Block::output);
  }
  call_runs(part.first_call, part.first_run, part.end_run, true, false);
  double zero = 0;
  for (const SignalSlice& s : part.outputs) {
    zero += finite_sum(signals_.data() + s.offset, static_cast<std::size_t>(s.width));
  }
  if (zero != 0) [[unlikely]]
    report_non_finite(part, major_time_);
  for (const Capture& c : part.captures) captured_[c.slot] = signals_[c.offset];
  for (int u : part.updates) {
    if (major_hit_[static_cast<std::size_t>(update_rates_[static_cast<std::size_t>(u)])]) {
      call(update_calls_[static_cast<std::size_t>(u)], &Block::update);
    }
  }
  call_runs(part.first_call, part.first_run, part.end_run, false, true);
}

void Simulation::compute_outputs(double t) {
  begin_evaluation(t, continuous_state_.data(), nullptr, true);
  place_state(continuous_state_.data());
  // Through locals: the compiler cannot know that a block's call leaves these vectors be.
  const int* rate = major_rates_.data();
  const char* hit = hit_.data();
  for (BlockCall *c = major_calls_.data(), *end = c + major_calls_.size(); c != end; ++c, ++rate) {
    if (*rate >= 0 && !hit[*rate]) continue;  // discrete and not hit: its output is held
    call(*c, &Block::output);
  }
}

void Simulation::minor_outputs(double t, double* x) {
  begin_evaluation(t, x, nullptr, false);
  place_state(x);
  call_each(minor_calls_, &Block::output);
}

void Simulation::evaluate_crossings(double t, double* x, std::vector<double>& g) {
  begin_evaluation(t, x, nullptr, false);
  for (std::size_t i = 0; i < crossing_calls_.size(); ++i) {
    const CompiledBlock& cb = model_.blocks[model_.crossing_blocks[i]];
    call(crossing_calls_[i], &Block::zero_crossings,
         std::span<double>(g.data() + cb.zero_crossing_offset,
                           static_cast<std::size_t>(cb.zero_crossing_count)));
  }
}

// A crossing function that changes sign at a stage and back before the step ends leaves no
// trace at the ends; the stages (dopri5's lie at 0.2, 0.3, 0.8, 0.89 and 1 of the step)
// catch most such double crossings for the price of the crossing functions alone.
void Simulation::watch_stage(double t, double* x) {
  evaluate_crossings(t, x, crossings_trial_);
  for (std::size_t i = 0; i < crossings_trial_.size(); ++i) {
    if (sign_changed(crossings_start_[i], crossings_trial_[i])) {
      stage_crossing_ = std::min(stage_crossing_, t);
      return;
    }
  }
}

bool Simulation::sign_changed(double a, double b) {
  return (a < 0 && b >= 0) || (a > 0 && b <= 0);
}

void Simulation::check_finite(double t, bool everything) const {
  double zero = 0;
  if (everything) {
    zero = finite_sum(signals_.data(), signals_.size());
  } else {
    for (const SignalSlice& s : every_step_outputs_) {
      zero += finite_sum(signals_.data() + s.offset, static_cast<std::size_t>(s.width));
    }
  }
  if (zero != 0) [[unlikely]]
    report_non_finite(t);
}

void Simulation::check_outputs_finite(int b, double t) const {
  const CompiledBlock& cb = model_.blocks[static_cast<std::size_t>(b)];
  for (std::size_t p = 0; p < cb.outputs.size(); ++p) {
    for (int i = 0; i < cb.outputs[p].width; ++i) {
      const double v = signals_[static_cast<std::size_t>(cb.outputs[p].offset + i)];
      if (std::isfinite(v)) continue;
      std::ostringstream message;
      message.precision(17);
      message << "output '" << cb.block->outputs()[p].name << "'";
      if (cb.outputs[p].width > 1) message << "[" << i << "]";
      message << " of block '" << cb.name << "' (" << cb.type << ") is " << non_finite_name(v)
              << " at t = " << t;
      throw SimulationError(cb.where, message.str(), t);
    }
  }
}

void Simulation::report_non_finite(const StagePart& part, double t) const {
  for (int b : part.blocks) check_outputs_finite(b, t);
  throw SimulationError({model_.file, 0}, "a signal is not finite at t = " + time_text(t), t);
}

void Simulation::report_non_finite(double t) const {
  // In execution order the first non-finite output is where the fault started: every
  // block before it produced finite values.
  for (int b : model_.constant_blocks) check_outputs_finite(b, t);
  for (int b : model_.major_blocks) check_outputs_finite(b, t);
  // Else a state no output shows (its copy heads the signal buffer).
  for (const CompiledBlock& cb : model_.blocks) {
    for (int i = 0; i < cb.continuous_size; ++i) {
      const double v = signals_[cb.continuous_offset + i];
      if (std::isfinite(v)) continue;
      std::ostringstream message;
      message.precision(17);
      message << "continuous state " << i << " of block '" << cb.name << "' (" << cb.type << ") is "
              << non_finite_name(v) << " at t = " << t;
      throw SimulationError(cb.where, message.str(), t);
    }
  }
  throw SimulationError({model_.file, 0}, "a signal is not finite at t = " + time_text(t), t);
}

void Simulation::solver_failed(const SolverFailure& failure, double t) const {
  std::string message = std::string(model_.solver) + " failed: " + failure.what();
  SourceLocation where{model_.file, 0};
  for (const CompiledBlock& cb : model_.blocks) {
    const int i = failure.worst_state();
    if (i >= cb.continuous_offset && i < cb.continuous_offset + cb.continuous_size) {
      message += "; the largest error estimate is in state " +
                 std::to_string(i - cb.continuous_offset) + " of block '" + cb.name + "' (" +
                 cb.type + ")";
      where = cb.where;
    }
  }
  throw SimulationError(where, message, t);
}

template <typename Value>
void Simulation::log_row(LogSink& log, double t, const std::vector<char>& hit, Value value) {
  bool due = false;
  for (std::size_t i = 0; i < model_.logs.size(); ++i) {
    const LogColumn& column = model_.logs[i];
    const bool now = column.rate == kContinuousRate || hit[static_cast<std::size_t>(column.rate)];
    row_[i] = now ? value(i) : kNotDue;
    due |= now;
  }
  if (!due) return;
  log.row(t, row_);
  ++rows_;
}

void Simulation::write_row(LogSink& log, double t) {
  log_row(log, t, hit_, [&](std::size_t i) { return signals_[model_.logs[i].offset]; });
}

// Multi-function Illinois on the dense output: the earliest sign change in (t, t + h].
// Returns the fraction of the step at which to end it, just past the crossing, so that the
// next major step sees the new sign.
double Simulation::locate_crossing(double t, double h, double hi) {
  // Past the crossing means strictly of the other sign: a function left at exactly zero
  // would leave the block in its old mode.
  auto past = [](double a, double b) { return (a < 0 && b > 0) || (a > 0 && b < 0); };
  double lo = 0;
  // The bracket's ends, in members sized once: no allocation per crossing.
  std::vector<double>& g_lo = crossings_lo_;
  std::vector<double>& g_hi = crossings_hi_;
  g_lo = crossings_start_;
  g_hi = crossings_end_;
  bool any_past = false;
  for (std::size_t i = 0; i < g_lo.size(); ++i) any_past |= past(g_lo[i], g_hi[i]);
  if (!any_past) return hi;  // touching zero at the end: stop there
  const double tolerance = 8 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
  int kept = 0;  // +1: the low end was kept last time, -1 the high end (Illinois)
  for (int iteration = 0; iteration < 200 && (hi - lo) * h > tolerance; ++iteration) {
    // The earliest secant root among the functions that cross in [lo, hi].
    double trial = hi;
    for (std::size_t i = 0; i < g_lo.size(); ++i) {
      if (!sign_changed(g_lo[i], g_hi[i])) continue;
      const double root = lo + (hi - lo) * g_lo[i] / (g_lo[i] - g_hi[i]);
      trial = std::min(trial, root);
    }
    // Strictly inside, so that the bracket always shrinks.
    const double inset = tolerance / h / 2;
    trial = std::clamp(trial, lo + inset, hi - inset);
    solver_->interpolate(trial, interpolated_);
    minor_outputs(t + trial * h, interpolated_.data());
    evaluate_crossings(t + trial * h, interpolated_.data(), crossings_trial_);
    bool crossed = false;
    for (std::size_t i = 0; i < g_lo.size(); ++i) crossed |= past(g_lo[i], crossings_trial_[i]);
    if (crossed) {
      hi = trial;
      g_hi = crossings_trial_;
      if (kept == -1) {
        for (double& g : g_lo) g /= 2;
      }
      kept = -1;
    } else {
      lo = trial;
      for (std::size_t i = 0; i < g_lo.size(); ++i) {
        // A function at exactly zero has not crossed yet: keep its old side's sign.
        if (crossings_trial_[i] != 0) g_lo[i] = crossings_trial_[i];
      }
      if (kept == 1) {
        for (double& g : g_hi) g /= 2;
      }
      kept = 1;
    }
  }
  return hi;
}

void Simulation::log_inside_step(double t0, double h, double t1, LogSink& log) {
  // `every` logs whose rate runs no block: their rows inside (t0, t1) come from the dense
  // output, so logging does not shorten the solver's steps.
  for (;;) {
    double next = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < model_.rates.size(); ++r) {
      if (!model_.rate_runs_blocks[r]) next = std::min(next, next_hit_[r]);
    }
    if (!(next < t1) || same_time(next, t1)) {
      std::fill(hit_.begin(), hit_.end(), 0);
      return;
    }
    for (std::size_t r = 0; r < model_.rates.size(); ++r) {
      hit_[r] = !model_.rate_runs_blocks[r] && same_time(next_hit_[r], next);
    }
    solver_->interpolate((next - t0) / h, interpolated_);
    begin_evaluation(next, interpolated_.data(), nullptr, false);
    place_state(interpolated_.data());
    call_each(continuous_calls_, &Block::output);  // all of them: any may be logged
    for (std::size_t i = 0; i < model_.logs.size(); ++i) {
      const LogColumn& column = model_.logs[i];
      row_[i] = column.rate >= 0 && hit_[column.rate] ? signals_[column.offset] : kNotDue;
    }
    log.row(next, row_);
    ++rows_;
    for (std::size_t r = 0; r < model_.rates.size(); ++r) {
      if (hit_[r]) next_hit_[r] = model_.rates[r].hit_time(++next_k_[r]);
    }
  }
}

double Simulation::integrate_adaptive(double t, double t_limit, LogSink* log, RunSummary& summary) {
  const bool locate = hold_mode_;
  stage_crossing_ = std::numeric_limits<double>::infinity();
  double h = 0;
  try {
    h = solver_->step(*continuous_, t, t_limit - t, continuous_state_);
  } catch (const SolverFailure& failure) {
    solver_failed(failure, t);
  }
  double t1 = h >= t_limit - t ? t_limit : t + h;
  bool at_crossing = false;
  if (locate) {
    // The bracket's high end: the step's end, or where a stage saw a sign change.
    minor_outputs(t1, continuous_state_.data());
    evaluate_crossings(t1, continuous_state_.data(), crossings_end_);
    double hi = 1;
    bool crossed = false;
    for (std::size_t i = 0; i < crossings_end_.size(); ++i) {
      crossed |= sign_changed(crossings_start_[i], crossings_end_[i]);
    }
    if (!crossed && stage_crossing_ < t1) {
      // Confirm on the dense output: at the stage's time, else on a few points before it.
      const double at_stage = (stage_crossing_ - t) / h;
      for (double theta : {at_stage, at_stage / 4, at_stage / 2, 3 * at_stage / 4}) {
        if (crossed || !(theta > 0)) continue;
        solver_->interpolate(theta, interpolated_);
        minor_outputs(t + theta * h, interpolated_.data());
        evaluate_crossings(t + theta * h, interpolated_.data(), crossings_end_);
        for (std::size_t i = 0; i < crossings_end_.size(); ++i) {
          crossed |= sign_changed(crossings_start_[i], crossings_end_[i]);
        }
        if (crossed) hi = theta;
      }
    }
    if (crossed) {
      const double theta = locate_crossing(t, h, hi);
      if (theta < 1) {
        solver_->interpolate(theta, continuous_state_);
        t1 = t + theta * h;
        at_crossing = true;
      }
      ++summary.zero_crossings;
    }
  }
  if (log != nullptr) log_inside_step(t, h, t1, *log);
  // A step that ends within rounding of a log's next hit ends on it, so that the row is at
  // the hit's time (0.0006, not 0.0006000000000000001). Not one ended just past a crossing.
  for (std::size_t r = 0; r < model_.rates.size() && !at_crossing; ++r) {
    if (same_time(next_hit_[r], t1) && next_hit_[r] <= t_limit) t1 = next_hit_[r];
  }
  if (!steps_measured_.empty()) measure_inside_step(t, h, t1);
  return t1;
}

void Simulation::evaluate_measured(double time, double t0, double h, double t1) {
  // At the step's end, the state the step reached (after a crossing, where it stopped).
  double* x = continuous_state_.data();
  if (model_.continuous_state_size > 0 && time != t1) {
    solver_->interpolate((time - t0) / h, interpolated_);
    x = interpolated_.data();
  }
  begin_evaluation(time, x, nullptr, false);
  place_state(x);
  call_each(metric_calls_, &Block::output);
}

void Simulation::measure_inside_step(double t0, double h, double t1) {
  bool due = false;
  for (int m : steps_measured_) due |= metrics_[static_cast<std::size_t>(m)].wants_step(t0, t1);
  if (!due) return;
  // The quarters once for every metric; what a metric needs besides (a peak it locates, a
  // window's end inside the step) it asks for.
  for (int k = 1; k <= 4; ++k) {
    evaluate_measured(k == 4 ? t1 : t0 + k * (t1 - t0) / 4, t0, h, t1);
    for (std::size_t j = 0; j < steps_measured_.size(); ++j) {
      step_quarters_[j][k - 1] = signals_[model_.metrics[steps_measured_[j]].offset];
    }
  }
  // Through std::ref: a std::function of the lambda itself would allocate (it captures more
  // than fits inside), at every step.
  int offset = 0;
  auto at = [&](double time) {
    evaluate_measured(time, t0, h, t1);
    return signals_[offset];
  };
  for (std::size_t j = 0; j < steps_measured_.size(); ++j) {
    offset = model_.metrics[steps_measured_[j]].offset;
    metrics_[steps_measured_[j]].add_step(t0, t1, step_quarters_[j], std::ref(at));
  }
}

RunSummary Simulation::run(LogSink* log, const Progress& progress) {
  calling_block_ = nullptr;
  for (auto& loop : loop_solvers_) loop->restart();
  try {
    RunSummary summary = run_steps(log, progress);
    for (const auto& loop : loop_solvers_) {
      summary.algebraic_solves += loop->solves();
      summary.newton_iterations += loop->iterations();
    }
    return summary;
  } catch (const SimulationError&) {
    throw;
  } catch (...) {
    // Not a verdict of the engine's: a block's code threw (a plugin's, most likely).
    const auto threw =
        std::find_if(model_.blocks.begin(), model_.blocks.end(),
                     [&](const CompiledBlock& b) { return b.block.get() == calling_block_; });
    if (threw == model_.blocks.end()) throw;
    const CompiledBlock& b = *threw;
    std::ostringstream message;
    message.precision(17);
    message << "block '" << b.name << "' (" << b.type << ", " << b.origin
            << ") threw at t = " << evaluation_.time << ": " << describe_exception();
    throw SimulationError(b.where, message.str(), evaluation_.time);
  }
}

template <typename Value>
void Simulation::add_metric_values(double t, const std::vector<char>& hit, bool all, Value value) {
  // A held signal changes only at its hits: sampled there (and at the ends), its integrals
  // are still exact.
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    const CompiledMetric& m = model_.metrics[i];
    if (all || !m.spec.held || (m.rate >= 0 && hit[static_cast<std::size_t>(m.rate)])) {
      metrics_[i].add(t, value(i));
    }
  }
}

void Simulation::add_metrics(double t, bool all) {
  add_metric_values(t, hit_, all,
                    [&](std::size_t i) { return signals_[model_.metrics[i].offset]; });
}

void Simulation::major_step_at_hit(double t, LogSink* log, bool first) {
  compute_outputs(t);
  check_finite(t, true);
  if (log != nullptr) write_row(*log, t);
  add_metrics(t, first);
}

// Only the continuous blocks change between hits (most major steps of a plant that is
// integrated finer than it is controlled), and only the logs and metrics of every step are
// due; `first`: the run's first major step, where every metric starts.
void Simulation::major_step_between_hits(double t, LogSink* log, bool first) {
  double* x = continuous_state_.data();
  begin_evaluation(t, x, nullptr, true);
  place_state(x);
  call_each(every_step_calls_, &Block::output);
  check_finite(t, false);
  if (log != nullptr && logs_every_step_) write_row(*log, t);
  if (metrics_every_step_ || first) add_metrics(t, first);
}

bool Simulation::begin_major_step_in_parts(double t, bool hit, LogSink* log, bool first) {
  double* x = continuous_state_.data();
  begin_evaluation(t, x, nullptr, true);
  place_state(x);
  if (hit) {
    const int* rate = hit_rest_rates_.data();
    for (BlockCall& c : hit_rest_calls_) {
      const int r = *rate++;
      if (r < 0 || hit_[static_cast<std::size_t>(r)]) call(c, &Block::output);
    }
  } else {
    call_each(between_hits_rest_calls_, &Block::output);
  }
  double zero = 0;
  for (const SignalSlice& s : hit ? hit_rest_checked_ : between_hits_rest_checked_) {
    zero += finite_sum(signals_.data() + s.offset, static_cast<std::size_t>(s.width));
  }
  if (zero != 0) [[unlikely]]
    return false;
  for (const Capture& c : rest_captures_) captured_[c.slot] = signals_[c.offset];
  major_due_ = true;
  major_time_ = t;
  major_first_ = first;
  major_log_ = log;
  if (hit) {
    major_hit_.assign(hit_.begin(), hit_.end());
  } else {
    std::fill(major_hit_.begin(), major_hit_.end(), 0);
  }
  return true;
}

void Simulation::end_major_step_in_parts() {
  major_due_ = false;
  if (major_log_ != nullptr) {
    log_row(*major_log_, major_time_, major_hit_, [&](std::size_t i) { return captured_[i]; });
  }
  add_metric_values(major_time_, major_hit_, major_first_,
                    [&](std::size_t i) { return captured_[model_.logs.size() + i]; });
}

void Simulation::take_pending_major_step_whole() {
  if (!major_due_) return;
  major_due_ = false;
  hit_ = major_hit_;
  if (std::find(hit_.begin(), hit_.end(), 1) != hit_.end()) {
    major_step_at_hit(major_time_, major_log_, major_first_);
  } else {
    major_step_between_hits(major_time_, major_log_, major_first_);
  }
  std::fill(hit_.begin(), hit_.end(), 0);
}

RunSummary Simulation::run_steps(LogSink* log, const Progress& progress) {
  std::fill(signals_.begin(), signals_.end(), 0.0);
  std::fill(continuous_state_.begin(), continuous_state_.end(), 0.0);
  std::fill(discrete_state_.begin(), discrete_state_.end(), 0.0);
  std::fill(modes_.begin(), modes_.end(), 0.0);  // "no mode yet", as the blocks read it
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  solver_ = make_solver(model_.solver, model_.continuous_state_size, model_.solver_settings);
  const bool adaptive = solver_->error_controlled() && model_.continuous_state_size > 0;
  hold_mode_ = adaptive && model_.zero_crossings && model_.zero_crossing_size > 0;
  major_steps_in_parts_ = !adaptive && parts_take_major_steps_ && solver_->integrates_in_parts() &&
                          stage_parts() > 1 && model_.continuous_state_size > 0;
  major_due_ = false;
  const bool leaves_state_in_stage = solver_->leaves_state_in_stage();
  state_placed_ = false;

  const double start = model_.start_time;
  const double stop = model_.stop_time;
  double* x = continuous_state_.data();
  begin_evaluation(start, x, nullptr, true);
  // The one call that writes the continuous state: through a Context that allows it.
  for (BlockCall& c : calls_) {
    InitialContext initial = detail::ContextAccess::initial(c.context);
    try {
      c.block->initialize(initial);
    } catch (...) {
      calling_block_ = c.block;  // as call() records it
      throw;
    }
  }
  call_each(constant_calls_, &Block::output);

  const std::size_t rate_count = model_.rates.size();
  next_k_.assign(rate_count, 0);
  next_hit_.assign(rate_count, 0.0);
  for (std::size_t r = 0; r < rate_count; ++r) {
    next_k_[r] = model_.rates[r].first_hit_at_or_after(start);
    next_hit_[r] = model_.rates[r].hit_time(next_k_[r]);
  }
  std::int64_t grid_k = static_cast<std::int64_t>(std::floor(start / model_.step));

  rows_ = 0;
  row_.assign(model_.logs.size(), kNotDue);
  metrics_.clear();
  steps_measured_.clear();
  for (std::size_t i = 0; i < model_.metrics.size(); ++i) {
    metrics_.emplace_back(model_.metrics[i].spec);
    if (metrics_.back().uses_steps()) steps_measured_.push_back(static_cast<int>(i));
  }
  step_quarters_.resize(steps_measured_.size());
  if (log != nullptr) {
    std::vector<std::string> names;
    for (const LogColumn& column : model_.logs) names.push_back(column.name);
    log->columns(names);
  }

  const SampleTime grid = SampleTime::discrete(model_.step);
  double grid_next = grid.hit_time(grid_k);
  RunSummary summary;
  double t = start;
  // The earliest next hit of any rate: between hits, a step tests this one time, not each
  // rate's (every next hit is at or after t, so a rate is hit at t only if this one is).
  auto earliest_hit = [&] {
    double earliest = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < rate_count; ++r) earliest = std::min(earliest, next_hit_[r]);
    return earliest;
  };
  double next_event = earliest_hit();
  // A major step goes into the parts, unless no step follows it.
  auto in_parts = [&](double at) {
    return major_steps_in_parts_ && at < stop && !same_time(at, stop) &&
           !stop_requested_.load(std::memory_order_relaxed);
  };
  // hit_ is set only while a step's hits are handled, and all 0 between them.
  std::fill(hit_.begin(), hit_.end(), 0);
  for (;;) {
    const bool any_hit = same_time(next_event, t);
    if (any_hit) {
      for (std::size_t r = 0; r < rate_count; ++r) hit_[r] = same_time(next_hit_[r], t);
    }
    if (in_parts(t) && begin_major_step_in_parts(t, any_hit, log, summary.major_steps == 0)) {
      // The rest at the step's first stage.
    } else if (any_hit) {
      major_step_at_hit(t, log, summary.major_steps == 0);
      begin_evaluation(t, x, nullptr, true);
      const int* rate = update_rates_.data();
      for (BlockCall& c : update_calls_) {
        if (hit_[*rate++]) call(c, &Block::update);
      }
    } else {
      major_step_between_hits(t, log, summary.major_steps == 0);
    }
    if (any_hit) {
      for (std::size_t r = 0; r < rate_count; ++r) {
        if (hit_[r]) next_hit_[r] = model_.rates[r].hit_time(++next_k_[r]);
      }
      std::fill(hit_.begin(), hit_.end(), 0);
      next_event = earliest_hit();
    }
    ++summary.major_steps;
    if (progress && summary.major_steps % 4096 == 0) progress(t);
    if (t >= stop || same_time(t, stop)) break;
    if (stop_requested_.load(std::memory_order_relaxed)) {
      take_pending_major_step_whole();
      throw SimulationStopped({model_.file, 0}, "stopped on request at t = " + time_text(t), t);
    }

    if (adaptive) {
      double t_next = stop;
      for (std::size_t r = 0; r < rate_count; ++r) {
        if (model_.rate_runs_blocks[r]) t_next = std::min(t_next, next_hit_[r]);
      }
      if (hold_mode_) evaluate_crossings(t, x, crossings_start_);
      t = integrate_adaptive(t, t_next, log, summary);
      next_event = earliest_hit();  // the rows logged inside the step moved their rates on
      continue;
    }
    // Fixed step: grid step after grid step to the next hit or the stop time, which the
    // loop above handles; the major steps on the way have no hit.
    const double until = std::min(stop, next_event);
    for (;;) {
      double t_next = until;
      if (model_.has_continuous_part) {
        // The next grid point after t, kept from step to step (a hit time costs a division).
        while (grid_next <= t + time_tolerance(t)) grid_next = grid.hit_time(++grid_k);
        t_next = std::min(t_next, grid_next);
      }
      if (model_.continuous_state_size > 0) {
        const double h = solver_->step(*continuous_, t, t_next - t, continuous_state_);
        state_placed_ = leaves_state_in_stage;
        if (major_due_) end_major_step_in_parts();
        t = h < t_next - t ? t + h : t_next;
      } else {
        // Without states a continuous signal is known at any time: its metrics reduce the
        // inside of the step too.
        if (!steps_measured_.empty()) measure_inside_step(t, t_next - t, t_next);
        t = t_next;
      }
      if (t >= until || same_time(until, t)) break;  // as the hit test above
      if (!in_parts(t) || !begin_major_step_in_parts(t, false, log, false)) {
        major_step_between_hits(t, log, false);
      }
      ++summary.major_steps;
      if (progress && summary.major_steps % 4096 == 0) progress(t);
      if (stop_requested_.load(std::memory_order_relaxed)) {
        take_pending_major_step_whole();
        throw SimulationStopped({model_.file, 0}, "stopped on request at t = " + time_text(t), t);
      }
    }
  }
  summary.end_time = t;
  summary.rows = rows_;
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    metrics_[i].add(t, signals_[model_.metrics[i].offset]);  // a held signal's last stretch
    summary.metrics.push_back({model_.metrics[i].name, metrics_[i].value()});
  }
  summary.solver = solver_->stats();
  return summary;
}

}  // namespace blockflow
