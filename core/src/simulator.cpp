#include "blockflow/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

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

// What a solver stage's calls write and read, element by element of the signal buffer: a
// stage writes the minor outputs and, through the derivatives, the copies of the states at
// the buffer's start (see Simulation::schedule_parts).
class StageAccess {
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

}  // namespace

// The continuous part as the solver sees it: at each stage, the continuous blocks' outputs
// and then the derivatives of the blocks with continuous state.
class Simulation::Continuous final : public OdeSystem {
 public:
  explicit Continuous(Simulation& simulation) : s_(simulation) {}
  int size() const override { return s_.model_.continuous_state_size; }
  // The signal buffer's copy of the state: a stage built there needs no copy.
  double* stage_state() override { return s_.signals_.data(); }
  void derivatives(double t, const double* x, double* dx, bool outputs_current) override {
    // Blocks read the state through the same view they initialize it with; at a stage they
    // only read it.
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
    const Context::Evaluation stage = s_.evaluation_;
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
      hit_(model.rates.size(), 0),
      continuous_(std::make_unique<Continuous>(*this)) {
  // Every block's ports side by side, so that the Contexts can point into one array (laid
  // out by Context::place, after the empty slices of the blocks without states).
  std::size_t ports = 2;
  for (const CompiledBlock& b : model.blocks) ports += b.inputs.size() + b.outputs.size() + 2;
  ports_.reserve(ports);
  ports_.resize(2);
  std::vector<Context::Placement> placed;
  placed.reserve(model.blocks.size());
  for (const CompiledBlock& b : model.blocks) {
    placed.push_back(Context::place(ports_, b.inputs, b.outputs,
                                    {b.continuous_offset, b.continuous_size},
                                    {b.discrete_offset, b.discrete_size}));
  }
  evaluation_.signals = signals_.data();
  evaluation_.discrete_state = discrete_state_.data();
  calls_.reserve(model.blocks.size());
  for (std::size_t i = 0; i < model.blocks.size(); ++i) {
    calls_.push_back({model.blocks[i].block.get(),
                      Context(ports_.data() + placed[i].outputs, placed[i].states, &evaluation_)});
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
  schedule_parts(schedule_stage(minor), options.calls_per_part);
  continuous_->count_parts();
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
  for (const LogColumn& column : model.logs) logs_every_step_ |= column.rate == kContinuousRate;
  for (const CompiledMetric& m : model.metrics) metrics_every_step_ |= !m.held;
  const std::size_t crossings = static_cast<std::size_t>(model.zero_crossing_size);
  crossings_start_.resize(crossings);
  crossings_end_.resize(crossings);
  crossings_trial_.resize(crossings);
  crossings_lo_.resize(crossings);
  crossings_hi_.resize(crossings);
  interpolated_.resize(continuous_state_.size());
}

Simulation::~Simulation() = default;

Simulation::Schedule Simulation::schedule(const std::vector<int>& blocks, Calls calls,
                                          std::vector<int>* chosen) const {
  Schedule schedule;
  schedule.reserve(blocks.size());
  for (int b : blocks) {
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
    StagePart part{c, stage_runs_.size(), 0, {}, {}, {}, {}};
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
  // Each update goes to the earliest part that writes what it reads, reads what it could
  // write (its outputs) or calls its block: before that part's stages it still sees the
  // hit's values, and it comes before every stage call that would see it.
  std::vector<int> first_part(model_.blocks.size(), std::numeric_limits<int>::max());
  std::vector<int> first_reader(slot.size(), std::numeric_limits<int>::max());
  for (std::size_t c = 0; c < calls; ++c) {
    int& first = first_part[static_cast<std::size_t>(stage_blocks[c])];
    first = std::min(first, part_of_call[c]);
    access.for_each_read(
        c, [&](std::size_t e) { first_reader[e] = std::min(first_reader[e], part_of_call[c]); });
  }
  for (std::size_t u = 0; u < model_.update_blocks.size(); ++u) {
    const CompiledBlock& b = model_.blocks[static_cast<std::size_t>(model_.update_blocks[u])];
    int part = first_part[static_cast<std::size_t>(model_.update_blocks[u])];
    for (const SignalSlice& in : b.inputs) {
      for_each_element(in, [&](std::size_t e) {
        const int w = access.writer(e);
        if (w >= 0) part = std::min(part, part_of_call[static_cast<std::size_t>(w)]);
      });
    }
    for (const SignalSlice& out : b.outputs) {
      for_each_element(out, [&](std::size_t e) { part = std::min(part, first_reader[e]); });
    }
    if (part == std::numeric_limits<int>::max()) part = 0;
    parts_[static_cast<std::size_t>(part)].updates.push_back(static_cast<int>(u));
  }
  part_values_.clear();
}

void Simulation::deferred_updates(const StagePart& part) {
  for (int u : part.updates) {
    if (update_hit_[static_cast<std::size_t>(update_rates_[static_cast<std::size_t>(u)])]) {
      call(update_calls_[static_cast<std::size_t>(u)], &Block::update);
    }
  }
}

void Simulation::call_part(const StagePart& part, int stage, bool outputs_current) {
  const std::size_t values = static_cast<std::size_t>(stage + 1) * shared_signals_;
  if (part_values_.size() < values) part_values_.resize(values);  // at the first step only
  double* saved = part_values_.data() + static_cast<std::size_t>(stage) * shared_signals_;
  double* signals = signals_.data();
  if (stage == 0 && updates_due_) deferred_updates(part);
  for (const SharedSignal& s : part.restores) signals[s.offset] = saved[s.slot];
  call_runs(part.first_call, part.first_run, part.end_run, !outputs_current);
  for (const SharedSignal& s : part.saves) saved[s.slot] = signals[s.offset];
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

void Simulation::report_non_finite(double t) const {
  // In execution order the first non-finite output is where the fault started: every
  // block before it produced finite values.
  auto check = [&](int b) {
    const CompiledBlock& cb = model_.blocks[b];
    for (std::size_t p = 0; p < cb.outputs.size(); ++p) {
      for (int i = 0; i < cb.outputs[p].width; ++i) {
        const double v = signals_[cb.outputs[p].offset + i];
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
  };
  for (int b : model_.constant_blocks) check(b);
  for (int b : model_.major_blocks) check(b);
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

void Simulation::write_row(LogSink& log, double t) {
  bool due = false;
  for (std::size_t i = 0; i < model_.logs.size(); ++i) {
    const LogColumn& column = model_.logs[i];
    const bool now = column.rate == kContinuousRate || hit_[column.rate];
    row_[i] = now ? signals_[column.offset] : kNotDue;
    due |= now;
  }
  if (!due) return;
  log.row(t, row_);
  ++rows_;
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
      }
      ++summary.zero_crossings;
    }
  }
  if (log != nullptr) log_inside_step(t, h, t1, *log);
  return t1;
}

RunSummary Simulation::run(LogSink* log, const Progress& progress) {
  calling_block_ = nullptr;
  try {
    return run_steps(log, progress);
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

void Simulation::add_metrics(double t, bool all) {
  // A held signal changes only at its hits: sampled there (and at the ends), its integrals
  // are still exact.
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    const CompiledMetric& m = model_.metrics[i];
    if (all || !m.held || (m.rate >= 0 && hit_[m.rate])) metrics_[i].add(t, signals_[m.offset]);
  }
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

RunSummary Simulation::run_steps(LogSink* log, const Progress& progress) {
  std::fill(signals_.begin(), signals_.end(), 0.0);
  std::fill(continuous_state_.begin(), continuous_state_.end(), 0.0);
  std::fill(discrete_state_.begin(), discrete_state_.end(), 0.0);
  solver_ = make_solver(model_.solver, model_.continuous_state_size, model_.solver_settings);
  const bool adaptive = solver_->error_controlled() && model_.continuous_state_size > 0;
  hold_mode_ = adaptive && model_.zero_crossings && model_.zero_crossing_size > 0;
  updates_in_parts_ = !adaptive && solver_->integrates_in_parts() && stage_parts() > 1 &&
                      model_.continuous_state_size > 0;
  updates_due_ = false;
  const bool leaves_state_in_stage = solver_->leaves_state_in_stage();
  state_placed_ = false;

  const double start = model_.start_time;
  const double stop = model_.stop_time;
  double* x = continuous_state_.data();
  begin_evaluation(start, x, nullptr, true);
  call_each(calls_, &Block::initialize);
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
  for (const CompiledMetric& m : model_.metrics) {
    metrics_.emplace_back(m.reduction, m.from, m.to, m.held);
  }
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
  // hit_ is set only while a step's hits are handled, and all 0 between them.
  std::fill(hit_.begin(), hit_.end(), 0);
  for (;;) {
    const bool any_hit = same_time(next_event, t);
    if (any_hit) {
      for (std::size_t r = 0; r < rate_count; ++r) hit_[r] = same_time(next_hit_[r], t);
      compute_outputs(t);
      check_finite(t, true);
      if (log != nullptr) write_row(*log, t);
      add_metrics(t, summary.major_steps == 0);
      begin_evaluation(t, x, nullptr, true);
      if (updates_in_parts_ && t < stop && !same_time(t, stop) &&
          !stop_requested_.load(std::memory_order_relaxed)) {
        update_hit_.assign(hit_.begin(), hit_.end());  // the step after makes them
        updates_due_ = true;
      } else {
        const int* rate = update_rates_.data();
        for (BlockCall& c : update_calls_) {
          if (hit_[*rate++]) call(c, &Block::update);
        }
      }
      for (std::size_t r = 0; r < rate_count; ++r) {
        if (hit_[r]) next_hit_[r] = model_.rates[r].hit_time(++next_k_[r]);
      }
      std::fill(hit_.begin(), hit_.end(), 0);
      next_event = earliest_hit();
    } else {
      major_step_between_hits(t, log, summary.major_steps == 0);
    }
    ++summary.major_steps;
    if (progress && summary.major_steps % 4096 == 0) progress(t);
    if (t >= stop || same_time(t, stop)) break;
    if (stop_requested_.load(std::memory_order_relaxed)) {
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
        updates_due_ = false;
        t = h < t_next - t ? t + h : t_next;
      } else {
        t = t_next;
      }
      if (t >= until || same_time(until, t)) break;  // as the hit test above
      major_step_between_hits(t, log, false);
      ++summary.major_steps;
      if (progress && summary.major_steps % 4096 == 0) progress(t);
      if (stop_requested_.load(std::memory_order_relaxed)) {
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
