#include "blockflow/simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "blockflow/error.h"

namespace blockflow {

// The continuous part as the solver sees it: at each stage, the continuous blocks' outputs
// and then the derivatives of the blocks with continuous state.
class Simulation::Continuous final : public OdeSystem {
 public:
  explicit Continuous(Simulation& simulation) : s_(simulation) {}
  int size() const override { return s_.model_.continuous_state_size; }
  void derivatives(double t, const double* x, double* dx, bool outputs_current) override {
    // Blocks read the state through the same view they initialize it with; at a stage they
    // only read it.
    double* state = const_cast<double*>(x);
    if (!outputs_current) {
      for (int b : s_.model_.minor_blocks) {
        Context c = s_.context(b, t, state, dx);
        s_.model_.blocks[b].block->output(c);
      }
    }
    for (int b : s_.model_.derivative_blocks) {
      Context c = s_.context(b, t, state, dx);
      s_.model_.blocks[b].block->derivatives(c);
    }
  }

 private:
  Simulation& s_;
};

Simulation::Simulation(const CompiledModel& model)
    : model_(model),
      signals_(static_cast<std::size_t>(model.signal_size), 0.0),
      continuous_state_(static_cast<std::size_t>(model.continuous_state_size), 0.0),
      discrete_state_(static_cast<std::size_t>(model.discrete_state_size), 0.0),
      hit_(model.rates.size(), 0),
      solver_(make_solver(model.solver, model.continuous_state_size)),
      continuous_(std::make_unique<Continuous>(*this)) {
  pointers_.reserve(model.blocks.size());
  rate_.reserve(model.blocks.size());
  for (const CompiledBlock& b : model.blocks) {
    Context::Pointers p;
    p.signals = signals_.data();
    p.inputs = b.inputs.data();
    p.outputs = b.outputs.data();
    p.continuous_size = b.continuous_size;
    p.discrete_state = discrete_state_.data() + b.discrete_offset;
    p.discrete_size = b.discrete_size;
    pointers_.push_back(p);
    rate_.push_back(b.rate);
  }
}

Simulation::~Simulation() = default;

Context Simulation::context(int block, double t, double* x, double* dx) {
  Context::Pointers p = pointers_[block];
  const int offset = model_.blocks[block].continuous_offset;
  p.continuous_state = x + offset;
  p.derivatives = dx != nullptr ? dx + offset : nullptr;
  return Context(t, p);
}

void Simulation::compute_outputs(const std::vector<int>& blocks, double t) {
  double* x = continuous_state_.data();
  for (int b : blocks) {
    const int rate = rate_[b];
    if (rate >= 0 && !hit_[rate]) continue;  // discrete and not hit: its output is held
    Context c = context(b, t, x, nullptr);
    model_.blocks[b].block->output(c);
  }
}

void Simulation::check_finite(double t) const {
  bool finite = true;
  for (double v : signals_) finite &= std::isfinite(v);
  if (finite) return;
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
        message << " of block '" << cb.name << "' (" << cb.type << ") is "
                << (std::isnan(v) ? "NaN"
                    : v > 0       ? "+Inf"
                                  : "-Inf")
                << " at t = " << t;
        throw SimulationError(cb.where, message.str(), t);
      }
    }
  };
  for (int b : model_.constant_blocks) check(b);
  for (int b : model_.major_blocks) check(b);
}

void Simulation::write_row(CsvWriter& csv, double t) {
  bool due = false;
  for (const LogColumn& column : model_.logs) {
    due = due || column.rate == kContinuousRate || hit_[column.rate];
  }
  if (!due) return;
  csv.begin_row(t);
  for (const LogColumn& column : model_.logs) {
    if (column.rate == kContinuousRate || hit_[column.rate]) {
      csv.value(signals_[column.offset]);
    } else {
      csv.empty();
    }
  }
  csv.end_row();
}

RunSummary Simulation::run(CsvWriter* csv, const Progress& progress) {
  std::fill(signals_.begin(), signals_.end(), 0.0);
  std::fill(continuous_state_.begin(), continuous_state_.end(), 0.0);
  std::fill(discrete_state_.begin(), discrete_state_.end(), 0.0);
  solver_ = make_solver(model_.solver, model_.continuous_state_size);

  const double start = model_.start_time;
  const double stop = model_.stop_time;
  double* x = continuous_state_.data();
  for (std::size_t b = 0; b < model_.blocks.size(); ++b) {
    Context c = context(static_cast<int>(b), start, x, nullptr);
    model_.blocks[b].block->initialize(c);
  }
  for (int b : model_.constant_blocks) {
    Context c = context(b, start, x, nullptr);
    model_.blocks[b].block->output(c);
  }

  const std::size_t rate_count = model_.rates.size();
  std::vector<std::int64_t> next_k(rate_count);
  std::vector<double> next_hit(rate_count);
  for (std::size_t r = 0; r < rate_count; ++r) {
    next_k[r] = model_.rates[r].first_hit_at_or_after(start);
    next_hit[r] = model_.rates[r].hit_time(next_k[r]);
  }
  std::int64_t grid_k = static_cast<std::int64_t>(std::floor(start / model_.step));

  if (csv != nullptr) {
    std::vector<std::string> header{"time"};
    for (const LogColumn& column : model_.logs) header.push_back(column.name);
    csv->write_header(header);
  }

  RunSummary summary;
  double t = start;
  for (;;) {
    for (std::size_t r = 0; r < rate_count; ++r) hit_[r] = same_time(next_hit[r], t);
    compute_outputs(model_.major_blocks, t);
    check_finite(t);
    if (csv != nullptr) write_row(*csv, t);
    for (int b : model_.update_blocks) {
      if (!hit_[rate_[b]]) continue;
      Context c = context(b, t, x, nullptr);
      model_.blocks[b].block->update(c);
    }
    for (std::size_t r = 0; r < rate_count; ++r) {
      if (hit_[r]) next_hit[r] = model_.rates[r].hit_time(++next_k[r]);
    }
    ++summary.major_steps;
    if (progress && summary.major_steps % 4096 == 0) progress(t);
    if (t >= stop || same_time(t, stop)) break;

    double t_next = stop;
    for (std::size_t r = 0; r < rate_count; ++r) t_next = std::min(t_next, next_hit[r]);
    if (model_.has_continuous_part) {
      while (uniform_grid_time(grid_k, model_.step) <= t + time_tolerance(t)) ++grid_k;
      t_next = std::min(t_next, uniform_grid_time(grid_k, model_.step));
    }
    if (model_.continuous_state_size > 0) {
      const double h = solver_->step(*continuous_, t, t_next - t, continuous_state_);
      t = h < t_next - t ? t + h : t_next;
    } else {
      t = t_next;
    }
  }
  summary.end_time = t;
  summary.rows = csv != nullptr ? csv->rows() : 0;
  summary.evaluations = solver_->evaluations();
  return summary;
}

}  // namespace blockflow
