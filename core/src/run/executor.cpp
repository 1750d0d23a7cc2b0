// The run: the blocks' Contexts laid out, the plan's call lists made calls, and the step
// loop of blockflow/simulator.h.
#include "run/executor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "algebraic_loop_solver.h"
#include "analytic_jacobian.h"
#include "blockflow/detail/context_layout.h"
#include "blockflow/error.h"
#include "jacobian_sparsity.h"
#include "run/gated_member.h"

namespace blockflow::detail {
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

}  // namespace

// The continuous part as the solver sees it: at each stage, the continuous blocks' outputs
// and then the derivatives of the blocks with continuous state; in parts, if planned so.
class Executor::Continuous final : public OdeSystem, private OdeSystemParts, private DaeSystem {
 public:
  explicit Continuous(Executor& executor) : e_(executor) {
    if (!e_.plan_.parts.empty()) set_parts(this);
    if (e_.model_.algebraic_size > 0) set_dae(this);
  }
  int size() const override { return e_.model_.continuous_state_size; }
  // The signal buffer's copy of the state: a stage built there needs no copy.
  double* stage_state() override { return e_.signals_.data(); }
  const JacobianSparsity* jacobian_sparsity() override {
    if (!sparsity_) {
      const OutputStates reads = output_state_dependence(e_.model_);
      sparsity_ = derivative_sparsity(e_.model_, reads);
      analytic_ = std::make_unique<AnalyticJacobian>(e_.model_, *sparsity_, reads);
    }
    return &*sparsity_;
  }
  const JacobianSparsity* residual_sparsity() override {
    if (!residual_sparsity_) residual_sparsity_ = detail::residual_sparsity(e_.model_);
    return &*residual_sparsity_;
  }
  std::span<const int> analytic_columns() override {
    jacobian_sparsity();
    return analytic_->columns();
  }
  bool jacobian(double t, const double* x, double* values) override {
    jacobian_sparsity();
    derivatives_at_.resize(static_cast<std::size_t>(size()));
    derivatives(t, x, derivatives_at_.data(), false);
    auto partials = [this](int b, BlockJacobian& partials) {
      Executor::BlockCall& call = e_.calls_[static_cast<std::size_t>(b)];
      try {
        return call.block->jacobian(call.context, partials);
      } catch (...) {
        if (e_.calling_block_ == nullptr) e_.calling_block_ = call.block;
        throw;
      }
    };
    try {
      return analytic_->evaluate(partials, values);
    } catch (const AnalyticJacobian::BadEntry& bad) {
      e_.calling_block_ = e_.calls_[static_cast<std::size_t>(bad.block)].block;
      throw;  // block_threw() names the block, for what the engine found wrong in its entries
    }
  }
  void derivatives(double t, const double* x, double* dx, bool outputs_current) override {
    // Blocks read the state through the view initialize() writes through; at a stage they
    // can only read it (Context::continuous_state is const).
    double* state = const_cast<double*>(x);
    // One evaluation for the stage's outputs and its derivatives (the solver's innermost
    // loop: a call less and five stores less per stage).
    e_.begin_evaluation(t, state, dx, outputs_current);
    if (outputs_current) {
      e_.call_each(e_.derivative_calls_, &Block::derivatives);
      return;
    }
    e_.place_state(x);
    if (e_.hold_mode_) [[unlikely]] {
      e_.call_each(e_.minor_calls_, &Block::output);
      watch_stage();
      e_.call_each(e_.derivative_calls_, &Block::derivatives);
      return;
    }
    e_.call_stage();
  }

 private:
  int count() const override { return static_cast<int>(e_.plan_.parts.size()); }
  std::span<const StateRange> states(int p) const override {
    return e_.plan_.parts[static_cast<std::size_t>(p)].states;
  }
  void derivatives(int p, int stage, double t, const double* x, double* dx,
                   bool outputs_current) override {
    e_.begin_evaluation(t, const_cast<double*>(x), dx, outputs_current);
    e_.call_part(e_.plan_.parts[static_cast<std::size_t>(p)], stage, outputs_current);
  }

  int algebraic_size() const override { return e_.model_.algebraic_size; }
  void algebraic_values(double* z) const override {
    for (const auto& loop : e_.loop_solvers_) {
      if (loop->algebraic()) loop->algebraic_values(z);
    }
  }
  void residuals(double t, const double* x, const double* z, double* dx, double* g) override {
    e_.given_algebraic_ = {z, g};
    try {
      derivatives(t, x, dx, false);
    } catch (...) {
      e_.given_algebraic_ = {};
      throw;
    }
    e_.given_algebraic_ = {};
  }

  // Out of the solver's innermost loop: a stage of an error-controlled solver that
  // locates zero crossings also looks for a sign change.
  [[gnu::noinline]] void watch_stage() {
    const Evaluation stage = e_.evaluation_;
    e_.watch_stage(stage.time, stage.state);
    e_.evaluation_ = stage;
  }

  Executor& e_;
  std::optional<JacobianSparsity> sparsity_, residual_sparsity_;
  std::unique_ptr<AnalyticJacobian> analytic_;  // with the sparsity
  std::vector<double> derivatives_at_;          // jacobian()'s evaluation's
};

Executor::Executor(const CompiledModel& model, const SimulationOptions& options,
                   const std::atomic<bool>& stop_requested)
    : model_(model),
      plan_(plan_run(model, {options.calls_per_part})),
      stop_requested_(stop_requested),
      signals_(static_cast<std::size_t>(model.signal_size), 0.0),
      continuous_state_(static_cast<std::size_t>(model.continuous_state_size), 0.0),
      discrete_state_(static_cast<std::size_t>(model.discrete_state_size), 0.0),
      modes_(static_cast<std::size_t>(model.mode_count), 0.0),
      scratch_(static_cast<std::size_t>(model.scratch_size), 0.0),
      hit_(model.rates.size(), 0),
      continuous_(std::make_unique<Continuous>(*this)) {
  // Every block's ports side by side, so that the Contexts can point into one array (laid
  // out by place, after the empty slices of the blocks without states).
  std::size_t ports = kSharedStateSlices;
  for (const CompiledBlock& b : model.blocks) {
    ports += b.inputs.size() + b.outputs.size() + kSharedStateSlices;
  }
  ports_.reserve(ports);
  ports_.resize(kSharedStateSlices);
  std::vector<Placement> placed;
  placed.reserve(model.blocks.size());
  for (const CompiledBlock& b : model.blocks) {
    placed.push_back(place(ports_, b.inputs, b.outputs,
                           {{b.continuous_offset, b.continuous_size},
                            {b.discrete_offset, b.discrete_size},
                            {b.mode_offset, b.mode_count},
                            {b.scratch_offset, b.scratch_size},
                            {std::max(b.resource, 0), b.resource >= 0 ? 1 : 0}}));
  }
  for (std::size_t b = 0; b < model.blocks.size(); ++b) {
    if (model.blocks[b].has_time_events) time_event_blocks_.push_back(static_cast<int>(b));
  }
  resources_.resize(static_cast<std::size_t>(model.resource_count));
  resource_pointers_.assign(resources_.size(), nullptr);
  evaluation_.resources = resource_pointers_.data();
  evaluation_.signals = signals_.data();
  evaluation_.discrete_state = discrete_state_.data();
  evaluation_.modes = modes_.data();
  evaluation_.scratch = scratch_.data();
  evaluation_.stop = &stop_request_;
  calls_.reserve(model.blocks.size());
  for (std::size_t i = 0; i < model.blocks.size(); ++i) {
    calls_.push_back({model.blocks[i].block.get(),
                      ContextAccess::context(ports_.data(), placed[i], &evaluation_)});
  }
  gate_conditional_subsystems();
  for (const AlgebraicLoop& loop : model.algebraic_loops) {
    std::vector<AlgebraicLoopSolver::Member> members;
    for (int b : loop.blocks) members.push_back({calls_[b].block, calls_[b].context});
    loop_solvers_.push_back(std::make_unique<AlgebraicLoopSolver>(
        model, loop, std::move(members), signals_.data(), &calling_block_, &given_algebraic_));
    loop_calls_.push_back({loop_solvers_.back().get(), calls_[loop.blocks.front()].context});
  }
  constant_calls_ = schedule(plan_.constant);
  major_calls_ = schedule(plan_.major);
  continuous_calls_ = schedule(plan_.continuous);
  every_step_calls_ = schedule(plan_.every_step);
  minor_calls_ = schedule(plan_.minor);
  derivative_calls_ = schedule(plan_.derivatives);
  update_calls_ = schedule(plan_.updates);
  step_update_calls_ = schedule(plan_.step_updates);
  crossing_calls_ = schedule(plan_.crossings);
  measured_calls_ = schedule(plan_.measured);
  stage_calls_ = schedule(plan_.stage);
  reset_calls_ = schedule(plan_.resets);
  events_possible_ = !reset_calls_.empty() || !model.conditional_subsystems.empty();
  for (const LogColumn& column : model.logs) logs_every_step_ |= column.rate == kContinuousRate;
  for (const CompiledMetric& m : model.metrics) metrics_every_step_ |= !m.spec.held;
  const std::size_t crossings = static_cast<std::size_t>(model.zero_crossing_size);
  crossings_start_.resize(crossings);
  crossings_end_.resize(crossings);
  crossings_trial_.resize(crossings);
  crossings_lo_.resize(crossings);
  crossings_hi_.resize(crossings);
  interpolated_.resize(continuous_state_.size());
}

Executor::~Executor() {
  release_resources();
}

OdeSystem& Executor::continuous_system() {
  return *continuous_;
}

Executor::Schedule Executor::schedule(const std::vector<PlannedCall>& planned) const {
  Schedule schedule;
  schedule.reserve(planned.size());
  for (const PlannedCall& c : planned) {
    schedule.push_back(c.loop >= 0 ? loop_calls_[static_cast<std::size_t>(c.loop)]
                                   : calls_[static_cast<std::size_t>(c.block)]);
  }
  return schedule;
}

void Executor::call_part(const StagePart& part, int stage, bool outputs_current) {
  const std::size_t shared = static_cast<std::size_t>(plan_.shared_signals);
  const std::size_t values = static_cast<std::size_t>(stage + 1) * shared;
  if (part_values_.size() < values) part_values_.resize(values);  // at the first step only
  double* saved = part_values_.data() + static_cast<std::size_t>(stage) * shared;
  double* signals = signals_.data();
  for (const SharedSignal& s : part.restores) signals[s.offset] = saved[s.slot];
  call_runs(part.first_call, part.first_run, part.end_run, !outputs_current);
  for (const SharedSignal& s : part.saves) saved[s.slot] = signals[s.offset];
}

void Executor::compute_outputs(double t) {
  begin_evaluation(t, continuous_state_.data(), nullptr, true);
  place_state(continuous_state_.data());
  // Through locals: the compiler cannot know that a block's call leaves these vectors be.
  const int* rate = plan_.major_rates.data();
  const char* hit = hit_.data();
  for (BlockCall *c = major_calls_.data(), *end = c + major_calls_.size(); c != end; ++c, ++rate) {
    if (*rate >= 0 && !hit[*rate]) continue;  // discrete and not hit: its output is held
    call(*c, &Block::output);
  }
}

void Executor::minor_outputs(double t, double* x) {
  begin_evaluation(t, x, nullptr, false);
  place_state(x);
  call_each(minor_calls_, &Block::output);
}

void Executor::check_finite(double t, bool everything) const {
  double zero = 0;
  if (everything) {
    zero = finite_sum(signals_.data(), signals_.size());
  } else {
    for (const SignalSlice& s : plan_.changing_between_hits) {
      zero += finite_sum(signals_.data() + s.offset, static_cast<std::size_t>(s.width));
    }
  }
  if (zero != 0) [[unlikely]]
    report_non_finite(t);
}

void Executor::write_row(LogSink& log, double t) {
  bool due = false;
  for (std::size_t i = 0; i < model_.logs.size(); ++i) {
    const LogColumn& column = model_.logs[i];
    const bool now = column.rate == kContinuousRate || hit_[static_cast<std::size_t>(column.rate)];
    row_[i] = now ? signals_[column.offset] : kNotDue;
    due |= now;
  }
  if (!due) return;
  log.row(t, row_);
  ++rows_;
}

template <typename Call>
auto Executor::guarded(Call&& body) {
  try {
    return body();
  } catch (const SimulationError&) {
    throw;
  } catch (...) {
    block_threw();
  }
}

RunSummary Executor::run(LogSink* log, const Simulation::Progress& progress) {
  // A run's resources last as long as it does, whichever way it ends.
  struct ReleaseResources {
    Executor& e;
    ~ReleaseResources() { e.release_resources(); }
  } release{*this};
  return guarded([&] {
    restart_run();
    begin_steps(log);
    advance_steps(log, progress, std::numeric_limits<double>::infinity());
    return end_steps();
  });
}

void Executor::restart_run() {
  calling_block_ = nullptr;
  for (auto& loop : loop_solvers_) loop->restart();
}

template <typename Call>
auto Executor::stepped(Call&& body) {
  // A run in steps that failed is over, as run() is: its resources released, and every
  // later call refused but a new start().
  try {
    return guarded(std::forward<Call>(body));
  } catch (...) {
    started_ = false;
    release_resources();
    throw;
  }
}

void Executor::start(LogSink* log) {
  started_ = true;
  stepped([&] {
    restart_run();
    begin_steps(log);
    show_outputs(stepping_.t);
  });
}

bool Executor::advance(double until, LogSink* log) {
  if (!started_) throw std::logic_error("Simulation::advance_to without a run started");
  if (inputs_changed_) {
    // What the blocks read from outside jumped: an event there, as a reset's.
    inputs_changed_ = false;
    state_placed_ = false;
    after_crossing_ = true;
    solver_->restart();
  }
  return stepped([&] { return !advance_steps(log, {}, until); });  // reached `until`
}

void Executor::refresh_outputs() {
  if (!started_) throw std::logic_error("Simulation::refresh_outputs without a run started");
  inputs_changed_ = true;
  stepped([&] { show_outputs(stepping_.t); });
}

RunSummary Executor::finish() {
  if (!started_) throw std::logic_error("Simulation::finish without a run started");
  started_ = false;
  RunSummary summary = guarded([&] { return end_steps(); });
  release_resources();
  return summary;
}

std::vector<double> Executor::start_jacobian(bool analytic) {
  const double t = model_.start_time;
  double* x = continuous_state_.data();
  begin_evaluation(t, x, nullptr, true);
  initialize_blocks();
  call_each(constant_calls_, &Block::output);
  std::fill(hit_.begin(), hit_.end(), 1);
  compute_outputs(t);
  std::fill(hit_.begin(), hit_.end(), 0);
  const int n = model_.continuous_state_size;
  std::vector<double> jacobian(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
  std::vector<char> given(static_cast<std::size_t>(n), 0);
  const std::vector<double> start(continuous_state_);
  if (analytic) {
    const JacobianSparsity& sparsity = *continuous_->jacobian_sparsity();
    std::vector<double> values(sparsity.rows.size());
    if (continuous_->jacobian(t, start.data(), values.data())) {
      for (int j : continuous_->analytic_columns()) {
        given[static_cast<std::size_t>(j)] = 1;
        for (int k = sparsity.column_starts[static_cast<std::size_t>(j)];
             k < sparsity.column_starts[static_cast<std::size_t>(j) + 1]; ++k) {
          jacobian[static_cast<std::size_t>(j) * static_cast<std::size_t>(n) +
                   static_cast<std::size_t>(sparsity.rows[static_cast<std::size_t>(k)])] =
              values[static_cast<std::size_t>(k)];
        }
      }
    }
  }
  std::vector<double> point(start), above(static_cast<std::size_t>(n)),
      below(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    if (given[static_cast<std::size_t>(j)]) continue;
    const std::size_t c = static_cast<std::size_t>(j);
    const double h =
        std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(start[c]));
    point[c] = start[c] + h;
    continuous_->derivatives(t, point.data(), above.data(), false);
    point[c] = start[c] - h;
    continuous_->derivatives(t, point.data(), below.data(), false);
    point[c] = start[c];
    for (int i = 0; i < n; ++i) {
      const std::size_t r = static_cast<std::size_t>(i);
      jacobian[c * static_cast<std::size_t>(n) + r] = (above[r] - below[r]) / (2 * h);
    }
  }
  return jacobian;
}

void Executor::add_metrics(double t, bool all) {
  // A held signal changes only at its hits: sampled there (and at the ends), its integrals
  // are still exact.
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    const CompiledMetric& m = model_.metrics[i];
    if (all || !m.spec.held || (m.rate >= 0 && hit_[static_cast<std::size_t>(m.rate)])) {
      metrics_[i].add(t, signals_[m.offset]);
    }
  }
}

void Executor::major_step_at_hit(double t, LogSink* log, bool first) {
  compute_outputs(t);
  check_finite(t, true);
  if (log != nullptr) write_row(*log, t);
  add_metrics(t, first);
  if (events_possible_ && reset_states(t, true)) {  // the instant's second row
    compute_outputs(t);
    check_finite(t, true);
    if (log != nullptr) write_row(*log, t);
    add_metrics(t, false);
  }
}

void Executor::outputs_between_hits(double t) {
  double* x = continuous_state_.data();
  begin_evaluation(t, x, nullptr, true);
  place_state(x);
  call_each(every_step_calls_, &Block::output);
}

// Only the continuous blocks change between hits (most major steps of a plant that is
// integrated finer than it is controlled), and only the logs and metrics of every step are
// due; `first`: the run's first major step, where every metric starts.
void Executor::major_step_between_hits(double t, LogSink* log, bool first) {
  outputs_between_hits(t);
  check_finite(t, false);
  if (log != nullptr && logs_every_step_) write_row(*log, t);
  if (metrics_every_step_ || first) add_metrics(t, first);
  if (events_possible_ && reset_states(t, false)) {  // the instant's second row
    outputs_between_hits(t);
    check_finite(t, false);
    if (log != nullptr && logs_every_step_) write_row(*log, t);
    if (metrics_every_step_) add_metrics(t, false);
  }
  call_each(step_update_calls_, &Block::update);
  finish_triggers();
}

bool Executor::reset_states(double t, bool at_hit) {
  // An enable may follow from another's outputs (a nested subsystem's from its parent's):
  // decided again from the outputs after each change, a pass per level at most.
  auto recompute = [&] {
    state_placed_ = false;  // a reset or states_when_enabling="reset" may have set the state
    if (at_hit) {
      compute_outputs(t);
    } else {
      outputs_between_hits(t);
    }
  };
  auto decide = [&] {
    bool changed = false;
    begin_evaluation(t, continuous_state_.data(), nullptr, true);
    for (std::size_t pass = 0; pass <= running_.size() && decide_conditions(false); ++pass) {
      changed = true;
      recompute();
      begin_evaluation(t, continuous_state_.data(), nullptr, true);
    }
    return changed;
  };
  begin_evaluation(t, continuous_state_.data(), nullptr, true);
  bool any = !running_.empty() && decide();
  int first = kNobody;
  for (std::size_t i = 0; i < reset_calls_.size(); ++i) {
    BlockCall& c = reset_calls_[i];
    ResetContext context = ContextAccess::reset(c.context);
    bool reset = false;
    try {
      reset = c.block->reset(context);
    } catch (...) {
      if (calling_block_ == nullptr) calling_block_ = c.block;  // as call() records it
      throw;
    }
    if (reset && first == kNobody) first = plan_.resets[i].block;
  }
  // A reset may switch an enable or make a trigger's edge (a trigger on the reset state):
  // decided again from the outputs after it.
  if (first != kNobody && !running_.empty()) {
    recompute();
    any |= decide();
  }
  if (first != kNobody) note_event(t, first);
  any |= first != kNobody;
  if (!any) return false;
  ++events_;
  // The signal buffer's copy of the state is the old one; the outputs of the instant's
  // second evaluation, and the updates after it, see a jump; the solver starts afresh.
  state_placed_ = false;
  after_crossing_ = true;
  solver_->restart();
  return true;
}

void Executor::note_event(double t, int who) {
  if (t == last_event_) return;  // a crossing and the reset it causes: one event
  // Closer than the interval, or than the location can tell events apart (16 ulps of t: at
  // a large t, more than the interval).
  const double close =
      std::max(model_.min_event_interval,
               16 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t)));
  events_in_a_row_ = t - last_event_ < close ? events_in_a_row_ + 1 : 0;
  last_event_ = t;
  if (events_in_a_row_ <= model_.max_consecutive_events) return;
  SourceLocation where{model_.file, 0};
  std::string whose = "the last";
  if (who >= 0) {
    const CompiledBlock& cb = model_.blocks[static_cast<std::size_t>(who)];
    where = cb.where;
    whose += " at block '" + cb.name + "'";
  } else if (who != kNobody) {
    const ConditionalSubsystem& e =
        model_.conditional_subsystems[static_cast<std::size_t>(-1 - who)];
    where = e.where;
    whose += " at " + e.title();
  }
  throw SimulationError(
      where,
      "events recur faster than the run can go on (Zeno behaviour): " +
          std::to_string(events_in_a_row_) + " in a row less than min_event_interval = " +
          time_text(model_.min_event_interval) + " s apart, " + whose + " at t = " + time_text(t) +
          " (raise max_consecutive_events, or end the run with a Stop block)",
      t);
}

const CompiledBlock& Executor::block_of(const void* ports) const {
  std::size_t b = 0;
  while (b + 1 < calls_.size() && ContextAccess::ports(calls_[b].context) != ports) ++b;
  return model_.blocks[b];
}

void Executor::release_resources() {
  // Last made, first destroyed, as a scope's objects are.
  for (std::size_t i = resources_.size(); i-- > 0;) {
    resource_pointers_[i] = nullptr;
    resources_[i].reset();
  }
}

double Executor::next_block_time_event(double t) {
  double earliest = std::numeric_limits<double>::infinity();
  for (int b : time_event_blocks_) {
    BlockCall& c = calls_[b];
    double next = earliest;
    try {
      next = model_.blocks[b].block->next_time_event(c.context);
    } catch (...) {
      if (calling_block_ == nullptr) calling_block_ = c.block;
      throw;
    }
    if (next > t && !same_time(next, t)) earliest = std::min(earliest, next);
  }
  return earliest;
}

void Executor::initialize_blocks() {
  release_resources();  // a run's Jacobian at the start (start_jacobian) may have left them
  for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
    const int r = model_.blocks[b].resource;
    if (r < 0) continue;
    // The block itself, not its call (a conditional subsystem's gate stands in its place).
    const Block* block = model_.blocks[b].block.get();
    try {
      resources_[r] = block->make_run_resource();
      if (resources_[r] == nullptr) throw std::logic_error("its make_run_resource() made none");
    } catch (...) {
      if (calling_block_ == nullptr) calling_block_ = block;
      throw;
    }
    resource_pointers_[r] = resources_[r].get();
  }
  // The one call that writes the continuous state: through a Context that allows it.
  for (BlockCall& c : calls_) {
    InitialContext initial = ContextAccess::initial(c.context);
    try {
      c.block->initialize(initial);
    } catch (...) {
      if (calling_block_ == nullptr) calling_block_ = c.block;  // as call() records it
      throw;
    }
  }
}

void Executor::begin_steps(LogSink* log) {
  std::fill(signals_.begin(), signals_.end(), 0.0);
  std::fill(continuous_state_.begin(), continuous_state_.end(), 0.0);
  std::fill(discrete_state_.begin(), discrete_state_.end(), 0.0);
  std::fill(modes_.begin(), modes_.end(), 0.0);  // "no mode yet", as the blocks read it
  std::fill(scratch_.begin(), scratch_.end(), 0.0);
  solver_ = make_solver(model_.solver, model_.continuous_state_size, model_.solver_settings);
  Stepping& s = stepping_;
  s = Stepping{};
  s.adaptive = solver_->error_controlled() && model_.continuous_state_size > 0;
  hold_mode_ = s.adaptive && model_.zero_crossings && model_.zero_crossing_size > 0;
  s.leaves_state_in_stage = solver_->leaves_state_in_stage();
  state_placed_ = false;
  after_crossing_ = false;
  stop_request_ = nullptr;
  last_event_ = -std::numeric_limits<double>::infinity();
  events_in_a_row_ = 0;
  events_ = 0;

  const double start = model_.start_time;
  // The header first: a fault in a block's first calls leaves a CSV with its header.
  if (log != nullptr) {
    std::vector<std::string> names;
    for (const LogColumn& column : model_.logs) names.push_back(column.name);
    log->columns(names);
  }
  begin_evaluation(start, continuous_state_.data(), nullptr, true);
  initialize_blocks();
  call_each(constant_calls_, &Block::output);

  const std::size_t rate_count = model_.rates.size();
  next_k_.assign(rate_count, 0);
  next_hit_.assign(rate_count, 0.0);
  for (std::size_t r = 0; r < rate_count; ++r) {
    next_k_[r] = model_.rates[r].first_hit_at_or_after(start);
    next_hit_[r] = model_.rates[r].hit_time(next_k_[r]);
  }
  s.grid_k = static_cast<std::int64_t>(std::floor(start / model_.step));

  rows_ = 0;
  row_.assign(model_.logs.size(), kNotDue);
  metrics_.clear();
  steps_measured_.clear();
  for (std::size_t i = 0; i < model_.metrics.size(); ++i) {
    metrics_.emplace_back(model_.metrics[i].spec);
    if (metrics_.back().uses_steps()) steps_measured_.push_back(static_cast<int>(i));
  }
  step_quarters_.resize(steps_measured_.size());

  s.grid_next = SampleTime::discrete(model_.step).hit_time(s.grid_k);
  s.t = start;
  s.next_event = earliest_hit();
  // hit_ is set only while a step's hits are handled, and all 0 between them.
  std::fill(hit_.begin(), hit_.end(), 0);
  if (!model_.conditional_subsystems.empty()) {
    // Each enable and trigger as its signal starts (the rates hit there computed too),
    // before the first row.
    for (std::size_t r = 0; r < rate_count; ++r) hit_[r] = same_time(next_hit_[r], s.t);
    start_conditions(s.t);
    std::fill(hit_.begin(), hit_.end(), 0);
  }
}

// The earliest next hit of any rate: between hits, a step tests this one time, not each
// rate's (every next hit is at or after t, so a rate is hit at t only if this one is).
double Executor::earliest_hit() const {
  double earliest = std::numeric_limits<double>::infinity();
  for (double hit : next_hit_) earliest = std::min(earliest, hit);
  return earliest;
}

bool Executor::advance_steps(LogSink* log, const Simulation::Progress& progress, double pause) {
  Stepping& s = stepping_;
  if (s.ended) return true;
  // The step loop's state in locals while it runs (the compiler cannot keep members in
  // registers across a block's call), stored back when it pauses or ends.
  double t = s.t;
  double next_event = s.next_event;
  std::int64_t grid_k = s.grid_k;
  double grid_next = s.grid_next;
  RunSummary& summary = s.summary;
  const bool adaptive = s.adaptive;
  const bool leaves_state_in_stage = s.leaves_state_in_stage;
  const double stop = model_.stop_time;
  const std::size_t rate_count = model_.rates.size();
  const SampleTime grid = SampleTime::discrete(model_.step);
  double* x = continuous_state_.data();
  const bool pauses = pause < std::numeric_limits<double>::infinity();
  auto reached = [](double time, double target) {
    return time >= target || same_time(time, target);
  };
  auto store = [&] {
    s.t = t;
    s.next_event = next_event;
    s.grid_k = grid_k;
    s.grid_next = grid_next;
  };
  auto stop_if_requested = [&] {
    if (stop_requested_.load(std::memory_order_relaxed)) {
      store();
      throw SimulationStopped({model_.file, 0}, "stopped on request at t = " + time_text(t), t);
    }
  };
  if (pauses && reached(t, pause)) return false;  // there already
  for (;;) {
    const bool any_hit = same_time(next_event, t);
    if (any_hit) {
      for (std::size_t r = 0; r < rate_count; ++r) hit_[r] = same_time(next_hit_[r], t);
      major_step_at_hit(t, log, summary.major_steps == 0);
      begin_evaluation(t, x, nullptr, true);
      const int* rate = plan_.update_rates.data();
      for (BlockCall& c : update_calls_) {
        if (hit_[*rate++]) call(c, &Block::update);
      }
      call_each(step_update_calls_, &Block::update);
      finish_triggers();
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
    if (stop_request_ != nullptr) break;  // a block's stop_run()
    if (t >= stop || same_time(t, stop)) break;
    stop_if_requested();

    // A block's own time event ends the step there, as a hit does.
    const double time_event = time_event_blocks_.empty() ? std::numeric_limits<double>::infinity()
                                                         : next_block_time_event(t);
    if (adaptive) {
      double t_next = std::min({stop, time_event, pause});
      for (std::size_t r = 0; r < rate_count; ++r) {
        if (model_.rate_runs_blocks[r]) t_next = std::min(t_next, next_hit_[r]);
      }
      if (hold_mode_) evaluate_crossings(t, x, crossings_start_);
      t = integrate_adaptive(t, t_next, log, summary);
      next_event = earliest_hit();  // the rows logged inside the step moved their rates on
    } else {
      // Fixed step: grid step after grid step to the next hit or the stop time, which the
      // loop above handles; the major steps on the way have no hit.
      double until = std::min({stop, next_event, time_event, pause});
      for (;;) {
        double t_next = until;
        if (model_.has_continuous_part) {
          // The next grid point after t, kept from step to step (a hit time costs a division).
          while (grid_next <= t + time_tolerance(t)) grid_next = grid.hit_time(++grid_k);
          t_next = std::min(t_next, grid_next);
        }
        if (model_.continuous_state_size > 0) {
          const double h = solver_->step(continuous_system(), t, t_next - t, continuous_state_);
          state_placed_ = leaves_state_in_stage;
          after_crossing_ = false;  // a reset's jump lies behind
          t = h < t_next - t ? t + h : t_next;
        } else {
          // Without states a continuous signal is known at any time: its metrics reduce the
          // inside of the step too.
          if (!steps_measured_.empty()) measure_inside_step(t, t_next - t, t_next);
          t = t_next;
          after_crossing_ = false;
        }
        if (t >= until || same_time(until, t)) break;  // as the hit test above
        major_step_between_hits(t, log, false);
        ++summary.major_steps;
        if (progress && summary.major_steps % 4096 == 0) progress(t);
        if (stop_request_ != nullptr) break;
        stop_if_requested();
        // An event there may have moved a block's next time event before `until`.
        if (!time_event_blocks_.empty()) until = std::min(until, next_block_time_event(t));
      }
      if (stop_request_ != nullptr) break;
    }
    // Paused before the major step at `pause`, which the next advance takes (with what the
    // blocks read from outside the model then); the outputs there shown meanwhile.
    if (pauses && reached(t, pause)) {
      store();
      show_outputs(t);
      return false;
    }
  }
  store();
  s.ended = true;
  return true;
}

void Executor::show_outputs(double t) {
  for (std::size_t r = 0; r < model_.rates.size(); ++r) hit_[r] = same_time(next_hit_[r], t);
  // A block's stop_run() is its major step's to decide, with what it reads then.
  const void* stop_request = stop_request_;
  compute_outputs(t);
  stop_request_ = stop_request;
  std::fill(hit_.begin(), hit_.end(), 0);
  check_finite(t, true);
}

RunSummary Executor::end_steps() {
  RunSummary summary = stepping_.summary;
  const double t = stepping_.t;
  if (stop_request_ != nullptr) summary.stopped_by = block_of(stop_request_).name;
  summary.end_time = t;
  summary.rows = rows_;
  summary.events = events_;
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    metrics_[i].add(t, signals_[model_.metrics[i].offset]);  // a held signal's last stretch
    summary.metrics.push_back({model_.metrics[i].name, metrics_[i].value()});
  }
  summary.solver = solver_->stats();
  for (const auto& loop : loop_solvers_) {
    summary.algebraic_solves += loop->solves();
    summary.newton_iterations += loop->iterations();
  }
  return summary;
}

}  // namespace blockflow::detail
