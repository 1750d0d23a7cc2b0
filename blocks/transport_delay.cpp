#include "transport_delay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "blockflow/error.h"
#include "blockflow/text.h"

namespace blockflow::blocks {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A buffer of at most this many samples: a mistyped one gets an error, not all memory.
constexpr int kMaxBuffer = 1 << 22;

int checked_buffer(double buffer) {
  if (!(buffer >= 4 && buffer <= kMaxBuffer && buffer == std::floor(buffer))) {
    throw BlockError("buffer (" + number_text(buffer) + ") must be a whole number from 4 to " +
                     std::to_string(kMaxBuffer) + ": the samples kept, one per major step");
  }
  return static_cast<int>(buffer);
}

// The initial output: one value for every element, or one per element.
int width_from(const Eigen::VectorXd& initial, int input_width) {
  return initial.size() > 1 ? static_cast<int>(initial.size()) : input_width;
}

void check_initial(const Eigen::VectorXd& initial, int u) {
  if (initial.size() == 0) throw BlockError("initial is empty; give one value, or one per element");
  if (initial.size() != 1 && initial.size() != u) {
    throw BlockError("input 'u' has width " + std::to_string(u) + ", but initial has " +
                     std::to_string(initial.size()) + " elements");
  }
}

void fill_initial(const Eigen::VectorXd& initial, Context::Vector y) {
  if (initial.size() == 1) {
    y.setConstant(initial[0]);
  } else {
    y = initial;
  }
}

}  // namespace

// --- History -----------------------------------------------------------------------------

int History::older_than(const Context::ConstVector& s, double t) const {
  int lo = 0, hi = held(s);
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (time(s, mid) < t) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

void History::record(Context::Vector s, double t, const Context::ConstVector& u,
                     const Context::ConstVector& integral, double earliest_needed) const {
  const Context::ConstVector view(s.data(), s.size());
  int n = held(view);
  if (n > 0 && time(view, n - 1) == t) {
    --n;  // the same major step again: its newer value
  } else if (n == capacity_) {
    // The oldest may go once two newer ones precede every time still asked for (the cubic
    // around the earliest of them keeps a sample on each side).
    if (!(time(view, 2) <= earliest_needed)) {
      const double held_span = t - time(view, 0), needed = t - earliest_needed;
      const double enough = std::ceil(capacity_ * needed / held_span) + 4;
      throw std::runtime_error(
          "its buffer of " + std::to_string(capacity_) + " samples is full, holding " +
          number_text(held_span) + " s of the " + number_text(needed) +
          " s it keeps: raise buffer, to about " + number_text(enough) + " at these steps");
    }
    s[1] = (static_cast<int>(s[1]) + 1) % capacity_;
    --n;
  }
  if (held(view) == 0) s[2] = t;
  const int at = slot(view, n);
  s[first_sample() + at] = t;
  s.segment(first_sample() + capacity_ + at * width_, width_) = u;
  s.segment(integral_at(), width_) = integral;
  s[0] = n + 1;
}

void History::mark(Context::Vector s, double t, int generation) {
  int n = marks(s);
  if (n > 0 && mark_time(s, n - 1) >= t) return;  // marked already
  if (n == kMarks) {  // the oldest goes: long passed, as marks come one per jump
    for (int i = 2; i < 2 * n; ++i) s[kHeader + i - 2] = s[kHeader + i];
    --n;
  }
  s[kHeader + 2 * n] = t;
  s[kHeader + 2 * n + 1] = generation;
  s[3] = n + 1;
}

std::pair<double, double> History::stretch(const Context::ConstVector& s, double at) const {
  const auto between = [&](bool jumps_only) {
    double from = -kInfinity, to = kInfinity;
    for (int i = 0; i < marks(s); ++i) {
      if (jumps_only && mark_generation(s, i) > 0) continue;
      const double m = mark_time(s, i);
      if (m <= at) {
        from = m;
      } else {
        to = m;
        break;
      }
    }
    return std::pair{from, to};
  };
  const auto bounds = between(false);
  const auto [first, end] = samples_in(s, bounds.first, bounds.second);
  if (end - first >= 2) return bounds;
  return between(true);
}

std::pair<int, int> History::samples_in(const Context::ConstVector& s, double from,
                                        double to) const {
  int end = older_than(s, to);
  // A kink's own sample belongs to both sides: the input is continuous there.
  if (end < held(s) && time(s, end) == to) {
    for (int i = 0; i < marks(s); ++i) {
      if (mark_time(s, i) == to && mark_generation(s, i) > 0) ++end;
    }
  }
  return {older_than(s, from), end};
}

double History::mark_before(const Context::ConstVector& s, double t) {
  double before = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < marks(s) && mark_time(s, i) < t; ++i) before = mark_time(s, i);
  return before;
}

void History::value_at(const Context::ConstVector& s, double at, double from, double to,
                       Context::Vector y) const {
  // The samples of the stretch [from, to): [first, end).
  auto [first, end] = samples_in(s, from, to);
  int lo = first;
  if (end <= first) {
    // None there yet (the stretch just began after the newest): what precedes it, held.
    lo = std::max(0, end - 1);
  } else if (end == held(s) && at > time(s, end - 1)) {
    // Past the newest sample (a delay shorter than the step): a straight line through the
    // last two. A cubic's extrapolation would feed a loop an unstable guess under a fixed
    // step. (Up to a mark, from the samples before it, the cubic goes on.)
    lo = std::max(first, end - 2);
  } else {
    // Two samples at or before `at` and two after, as far as the stretch allows.
    const int j = std::clamp(older_than(s, at) - 2, first, std::max(first, end - 4));
    lo = j;
    end = std::min(end, j + 4);
  }
  // Lagrange's form through the m samples from lo: weights once, for every element.
  const int m = end - lo;
  double w[4];
  for (int a = 0; a < m; ++a) {
    double weight = 1;
    for (int b = 0; b < m; ++b) {
      if (b != a) weight *= (at - time(s, lo + b)) / (time(s, lo + a) - time(s, lo + b));
    }
    w[a] = weight;
  }
  for (int i = 0; i < width_; ++i) {
    double sum = 0;
    for (int a = 0; a < m; ++a) sum += w[a] * value(s, lo + a, i);
    y[i] = sum;
  }
}

bool History::jumped(const Context::ConstVector& s, const Context::ConstVector& u,
                     const Context::ConstVector& integral, double t) const {
  if (held(s) == 0) return false;
  const int newest = held(s) - 1;
  const double h = t - time(s, newest);
  if (!(h > 0)) return false;
  for (int i = 0; i < width_; ++i) {
    const double before = value(s, newest, i), change = u[i] - before;
    const double area = integral[i] - s[integral_at() + i];
    const double off = std::abs(area - h * (before + u[i]) / 2);
    if (change != 0 && off > 0.25 * h * std::abs(change)) return true;
  }
  return false;
}

// --- HistoryDelay ------------------------------------------------------------------------

HistoryDelay::HistoryDelay(Eigen::VectorXd initial, int buffer)
    : initial_(std::move(initial)), buffer_(checked_buffer(buffer)) {
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
}

void HistoryDelay::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  out[0] = width_from(initial_, in[0]);
}

void HistoryDelay::configure_history(Configuration& config) {
  const int u = config.input_width(0);
  check_initial(initial_, u);
  history_ = History(buffer_, u);
  config.set_discrete_state_size(history_.state_size());
  config.set_updated_at_major_steps();
  config.set_continuous_state_size(u);  // the input's integral: for the solver's steps
}

void HistoryDelay::give_initial(Context& c) const {
  fill_initial(initial_, c.output(0));
}

// --- TransportDelay ----------------------------------------------------------------------

TransportDelay::TransportDelay(double delay, Eigen::VectorXd initial, int buffer)
    : HistoryDelay(std::move(initial), buffer), delay_(delay) {
  if (!(delay > 0) || !std::isfinite(delay)) {
    throw BlockError("delay (" + number_text(delay) +
                     ") must be positive and finite (a delay of 0 is the signal itself)");
  }
  declare_output("y");
  declare_sample_time(SampleTime::continuous());
}

void TransportDelay::configure(Configuration& config) {
  configure_history(config);
  config.set_zero_crossing_count(1);  // the next passage of a mark
}

double TransportDelay::next_passage(const Context::ConstVector& s) const {
  if (History::empty(s)) return kInfinity;
  // Those at or before the last major step were landed on (or stepped over, at fixed steps).
  const double newest = history_.newest(s);
  for (int i = 0; i < History::marks(s); ++i) {
    const double passage = History::mark_time(s, i) + delay_;
    if (passage > newest) return passage;
  }
  return kInfinity;
}

void TransportDelay::output(Context& c) const {
  const Context::ConstVector s(c.discrete_state().data(), c.discrete_state().size());
  const double at = c.time() - delay_;
  // Off a major step (a stage, a row inside a step) at a mark's time exactly: its left side,
  // as a Step gives before its time.
  const bool left = !c.major_step();
  if (History::empty(s) || at < History::start(s) || (left && at == History::start(s))) {
    give_initial(c);
    return;
  }
  auto [from, to] = history_.stretch(s, at);
  if (left && at == from) {
    to = from;
    from = History::mark_before(s, to);
  }
  // Through a step that locates the output's next passage of a mark, the stretch before
  // that mark, continued: the solver integrates a smooth function up to the passage.
  if (c.hold_mode()) {
    const double mark = next_passage(s) - delay_;
    if (at >= mark) {
      if (mark <= History::start(s)) {
        give_initial(c);
        return;
      }
      from = History::mark_before(s, mark);
      to = mark;
    }
  }
  history_.value_at(s, at, from, to, c.output(0));
}

void TransportDelay::update(Context& c) const {
  auto s = c.discrete_state();
  const Context::ConstVector view(s.data(), s.size());
  const double t = c.time();
  const auto u = c.input(0);
  // The start (y jumps from initial at t0 + delay); a switch located just before this step
  // where the input jumped with it; its own passage of a mark, which in a loop comes back as
  // a kink (up to kGenerations).
  int generation = -1;  // of the mark this sample makes; -1: none
  if (History::empty(view)) {
    generation = 0;
  } else if (c.after_crossing()) {
    const double newest = history_.newest(view);
    for (int i = 0; i < History::marks(view); ++i) {
      const double passage = History::mark_time(view, i) + delay_;
      if (passage > newest && passage <= t) {
        generation = std::max(generation, History::mark_generation(view, i) + 1);
      }
    }
    if (generation >= kGenerations) generation = -1;
    if (history_.jumped(view, u, c.continuous_state(), t)) generation = 0;
  }
  history_.record(s, t, u, c.continuous_state(), t - delay_);
  if (generation >= 0) History::mark(s, t, generation);
}

void TransportDelay::zero_crossings(Context& c, std::span<double> g) const {
  const Context::ConstVector s(c.discrete_state().data(), c.discrete_state().size());
  const double passage = next_passage(s);
  g[0] = std::isfinite(passage) ? c.time() - passage : 1;
}

BlockType TransportDelay::type() {
  using K = ParameterKind;
  return {"TransportDelay",
          "y(t) = u(t - delay), initial before t0 + delay (Simulink's Transport Delay): the "
          "input kept at each major step, the solver's steps resolving it (the block integrates "
          "it as states of its own), and interpolated by a cubic through four samples, "
          "extrapolated along the last two for a delay shorter than the step. No cubic spans the "
          "start or a jump of the input at a located switch, and where y passes one (mark + "
          "delay) is located",
          {{"delay", K::kScalar, "1", "the delay, > 0"},
           {"initial", K::kVector, "0", "y while t - delay is before the start"},
           {"buffer", K::kScalar, "65536",
            "the samples kept: at least the major steps one delay spans (an error says when it "
            "is too few)"}},
          {{"u", "any width (no direct feedthrough)"}},
          {{"y", "u delayed"}},
          [](const ParameterValues& p) {
            return std::make_unique<TransportDelay>(p.scalar("delay"), p.vector("initial"),
                                                    checked_buffer(p.scalar("buffer")));
          },
          "t - (mark + delay) for the next mark (the start, a jump of u at a switch) y has yet to "
          "pass"};
}

// --- VariableTransportDelay --------------------------------------------------------------
//
// Modes: whether y was still initial at the last major step (-1) or not (1), and the
// stretch [from, to) of the history the delayed time was in, held through a step that
// locates the delayed time reaching `to`.

VariableTransportDelay::VariableTransportDelay(double maximum_delay, Eigen::VectorXd initial,
                                               int buffer)
    : HistoryDelay(std::move(initial), buffer), maximum_delay_(maximum_delay) {
  if (!(maximum_delay > 0) || !std::isfinite(maximum_delay)) {
    throw BlockError("maximum_delay (" + number_text(maximum_delay) +
                     ") must be positive and finite");
  }
  declare_input("d", 1);  // one delay for every element, read now: y depends on it directly
  declare_output("y");
  declare_sample_time(SampleTime::continuous());
}

void VariableTransportDelay::configure(Configuration& config) {
  configure_history(config);
  config.set_mode_count(3);
  config.set_zero_crossing_count(1);  // the delayed time reaching the next mark
}

void VariableTransportDelay::output(Context& c) const {
  const Context::ConstVector s(c.discrete_state().data(), c.discrete_state().size());
  const double at = c.time() - std::clamp(c.input_value(1), 0.0, maximum_delay_);
  auto mode = c.modes();
  bool initial = false;
  double from = -kInfinity, to = kInfinity;
  if (c.hold_mode() && mode[0] != 0) {
    initial = mode[0] < 0;
    from = mode[1];
    to = mode[2];
  } else if (History::empty(s) || at < History::start(s) ||
             (!c.major_step() && at == History::start(s))) {
    initial = true;
    to = History::empty(s) ? c.time() : History::start(s);
  } else {
    std::tie(from, to) = history_.stretch(s, at);
    if (!c.major_step() && at == from) {  // a mark's left side, off a major step
      to = from;
      from = History::mark_before(s, to);
    }
  }
  if (c.major_step()) {
    mode[0] = initial ? -1 : 1;
    mode[1] = from;
    mode[2] = to;
  }
  if (initial) {
    give_initial(c);
    return;
  }
  history_.value_at(s, std::max(at, History::start(s)), from, to, c.output(0));
}

void VariableTransportDelay::update(Context& c) const {
  auto s = c.discrete_state();
  const Context::ConstVector view(s.data(), s.size());
  const double t = c.time();
  const bool mark =
      History::empty(view) ||
      (c.after_crossing() && history_.jumped(view, c.input(0), c.continuous_state(), t));
  history_.record(s, t, c.input(0), c.continuous_state(), t - maximum_delay_);
  if (mark) History::mark(s, t, 0);
}

void VariableTransportDelay::zero_crossings(Context& c, std::span<double> g) const {
  const double at = c.time() - std::clamp(c.input_value(1), 0.0, maximum_delay_);
  const double to = c.modes()[2];
  g[0] = c.modes()[0] != 0 && std::isfinite(to) ? at - to : 1;
}

BlockType VariableTransportDelay::type() {
  using K = ParameterKind;
  return {
      "VariableTransportDelay",
      "y(t) = u(t - d(t)), the delay d an input clamped to [0, maximum_delay], initial "
      "while t - d is before the start (Simulink's Variable Transport Delay); the history "
      "kept and interpolated as TransportDelay's, and where t - d reaches the start or a "
      "jump of u is located",
      {{"maximum_delay", K::kScalar, "10", "the largest delay kept, > 0"},
       {"initial", K::kVector, "0", "y while t - d is before the start"},
       {"buffer", K::kScalar, "65536",
        "the samples kept: at least the major steps maximum_delay spans"}},
      {{"u", "any width (no direct feedthrough)"}, {"d", "the delay, scalar (direct feedthrough)"}},
      {{"y", "u delayed by d"}},
      [](const ParameterValues& p) {
        return std::make_unique<VariableTransportDelay>(
            p.scalar("maximum_delay"), p.vector("initial"), checked_buffer(p.scalar("buffer")));
      },
      "t - d - the next mark (the start, a jump of u at a switch) of the stretch it is in"};
}

void register_transport_delay_blocks(BlockRegistry& registry) {
  registry.add(TransportDelay::type());
  registry.add(VariableTransportDelay::type());
}

}  // namespace blockflow::blocks
