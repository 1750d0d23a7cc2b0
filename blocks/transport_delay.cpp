#include "transport_delay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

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

bool History::landed_at(const Context::ConstVector& s, double t) const {
  if (!std::isfinite(t)) return false;
  const int j = older_than(s, t);
  // Just past it, as the engine ends a step at a located crossing.
  return j < held(s) &&
         time(s, j) - t <= 64 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
}

void History::record(Context::Vector s, double t, const Context::ConstVector& u,
                     double earliest_needed) const {
  const Context::ConstVector view(s.data(), s.size());
  int n = held(view);
  if (n > 0 && time(view, n - 1) == t) {
    --n;  // the same major step again: its newer value
  } else if (n == capacity_) {
    // The oldest may go once two newer ones precede every time still asked for (the cubic
    // around the earliest of them keeps a sample on each side).
    if (!(time(view, 2) <= earliest_needed)) {
      throw std::runtime_error(
          "its buffer of " + std::to_string(capacity_) +
          " samples is full: the delay spans more major steps than that; raise buffer");
    }
    s[1] = (static_cast<int>(s[1]) + 1) % capacity_;
    --n;
  }
  if (held(view) == 0) s[2] = t;
  const int at = slot(view, n);
  s[kHeader + at] = t;
  s.segment(kHeader + capacity_ + at * width_, width_) = u;
  s[0] = n + 1;
}

void History::value_at(const Context::ConstVector& s, double at, double from, double to,
                       Context::Vector y) const {
  // The samples of the stretch [from, to): [first, end).
  const int first = older_than(s, from);
  int end = older_than(s, to);
  int lo = first;
  if (end <= first) {
    // None there yet (the stretch just began after the newest): extrapolate what precedes it.
    lo = std::max(0, end - 4);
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

// --- TransportDelay ----------------------------------------------------------------------

TransportDelay::TransportDelay(double delay, Eigen::VectorXd initial, int buffer)
    : delay_(delay), initial_(std::move(initial)), buffer_(checked_buffer(buffer)) {
  if (!(delay > 0) || !std::isfinite(delay)) {
    throw BlockError("delay (" + number_text(delay) +
                     ") must be positive and finite (a delay of 0 is the signal itself)");
  }
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
  declare_output("y");
  declare_sample_time(SampleTime::continuous());
}

void TransportDelay::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  out[0] = width_from(initial_, in[0]);
}

void TransportDelay::configure(Configuration& config) {
  check_initial(initial_, config.input_width(0));
  history_ = History(buffer_, config.input_width(0));
  config.set_discrete_state_size(history_.state_size());
  config.set_updated_at_major_steps();
  config.set_zero_crossing_count(1);  // the next breakpoint
}

void TransportDelay::output(Context& c) const {
  const Context::ConstVector s(c.discrete_state().data(), c.discrete_state().size());
  const double at = c.time() - delay_;
  if (History::empty(s) || at < History::start(s)) {
    fill_initial(initial_, c.output(0));
    return;
  }
  // The smooth stretch `at` lies in: between two breakpoints, or after the last (-1: before
  // the start). Through a step that locates the next breakpoint, the stretch of the last
  // major step, continued: the solver integrates a smooth function up to the breakpoint.
  // In the input's time the stretches start at t0 and at the breakpoints but the last
  // (t0 + k delay for k < kBreakpoints), where the input was sampled as the solver landed
  // on them. One the solver did not land on (fixed steps) bounds no stretch: a kink there
  // was smeared anyway, and a smooth input keeps its four samples.
  const double t0 = History::start(s);
  double k = std::min(std::floor((at - t0) / delay_), double{kBreakpoints - 1});
  const double next = s[3];
  if (c.hold_mode() && next <= kBreakpoints) k = std::min(k, next - 2);
  if (k < 0) {
    fill_initial(initial_, c.output(0));
    return;
  }
  const double from = t0 + k * delay_;
  const double to = k + 1 < kBreakpoints ? t0 + (k + 1) * delay_ : kInfinity;
  history_.value_at(s, at, history_.landed_at(s, from) ? from : -kInfinity,
                    history_.landed_at(s, to) ? to : kInfinity, c.output(0));
}

void TransportDelay::update(Context& c) const {
  auto s = c.discrete_state();
  const double t = c.time();
  history_.record(s, t, c.input(0), t - delay_);
  // Past a breakpoint: watch for the next one.
  if (s[3] == 0) s[3] = 1;
  while (s[3] <= kBreakpoints && t >= History::start(s) + s[3] * delay_) s[3] += 1;
}

void TransportDelay::zero_crossings(Context& c, std::span<double> g) const {
  const Context::ConstVector s(c.discrete_state().data(), c.discrete_state().size());
  const double next = s[3];
  g[0] =
      History::empty(s) || next > kBreakpoints ? 1 : c.time() - (History::start(s) + next * delay_);
}

BlockType TransportDelay::type() {
  using K = ParameterKind;
  return {"TransportDelay",
          "y(t) = u(t - delay), initial before t0 + delay (Simulink's Transport Delay): the "
          "input kept at each major step and interpolated by a cubic through four samples, "
          "extrapolated for a delay shorter than the step; t0 + delay, where y jumps, and the "
          "kinks it causes at t0 + 2 delay and t0 + 3 delay are located. An input that jumps "
          "between major steps is delayed interpolated: delay a discrete signal at its rate",
          {{"delay", K::kScalar, "1", "the delay, > 0"},
           {"initial", K::kVector, "0", "y while t - delay is before the start"},
           {"buffer", K::kScalar, "4096",
            "the samples kept: at least the major steps one delay spans (an error says when it "
            "is too few)"}},
          {{"u", "any width (no direct feedthrough)"}},
          {{"y", "u delayed"}},
          [](const ParameterValues& p) {
            return std::make_unique<TransportDelay>(p.scalar("delay"), p.vector("initial"),
                                                    checked_buffer(p.scalar("buffer")));
          },
          "t - (t0 + k delay) for the next k of 1, 2, 3: where y jumps, then the kinks"};
}

// --- VariableTransportDelay --------------------------------------------------------------

VariableTransportDelay::VariableTransportDelay(double maximum_delay, Eigen::VectorXd initial,
                                               int buffer)
    : maximum_delay_(maximum_delay), initial_(std::move(initial)), buffer_(checked_buffer(buffer)) {
  if (!(maximum_delay > 0) || !std::isfinite(maximum_delay)) {
    throw BlockError("maximum_delay (" + number_text(maximum_delay) +
                     ") must be positive and finite");
  }
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
  declare_input("d", 1);  // one delay for every element, read now: y depends on it directly
  declare_output("y");
  declare_sample_time(SampleTime::continuous());
}

void VariableTransportDelay::infer_output_widths(std::span<const int> in,
                                                 std::span<int> out) const {
  out[0] = width_from(initial_, in[0]);
}

void VariableTransportDelay::configure(Configuration& config) {
  const int u = config.input_width(0);
  check_initial(initial_, u);
  history_ = History(buffer_, u);
  config.set_discrete_state_size(history_.state_size());
  config.set_updated_at_major_steps();
  config.set_zero_crossing_count(1);  // t - d(t) reaching the start
  config.set_mode_count(1);           // 1: delaying the history, -1: still initial
}

void VariableTransportDelay::output(Context& c) const {
  const Context::ConstVector s(c.discrete_state().data(), c.discrete_state().size());
  const double delay = std::clamp(c.input_value(1), 0.0, maximum_delay_);
  const double at = c.time() - delay;
  auto mode = c.modes();
  // Through a step that locates t - d reaching the start: the branch of the last major step.
  const bool initial =
      c.hold_mode() && mode[0] != 0 ? mode[0] < 0 : History::empty(s) || at < History::start(s);
  if (c.major_step()) mode[0] = initial ? -1 : 1;
  if (initial) {
    fill_initial(initial_, c.output(0));
    return;
  }
  history_.value_at(s, std::max(at, History::start(s)), History::start(s), kInfinity, c.output(0));
}

void VariableTransportDelay::update(Context& c) const {
  history_.record(c.discrete_state(), c.time(), c.input(0), c.time() - maximum_delay_);
}

void VariableTransportDelay::zero_crossings(Context& c, std::span<double> g) const {
  const Context::ConstVector s(c.discrete_state().data(), c.discrete_state().size());
  const double delay = std::clamp(c.input_value(1), 0.0, maximum_delay_);
  g[0] = History::empty(s) ? 1 : c.time() - delay - History::start(s);
}

BlockType VariableTransportDelay::type() {
  using K = ParameterKind;
  return {
      "VariableTransportDelay",
      "y(t) = u(t - d(t)), the delay d an input clamped to [0, maximum_delay], initial "
      "while t - d is before the start (Simulink's Variable Transport Delay); the history "
      "interpolated as TransportDelay's",
      {{"maximum_delay", K::kScalar, "10", "the largest delay kept, > 0"},
       {"initial", K::kVector, "0", "y while t - d is before the start"},
       {"buffer", K::kScalar, "4096",
        "the samples kept: at least the major steps maximum_delay spans"}},
      {{"u", "any width (no direct feedthrough)"}, {"d", "the delay, scalar (direct feedthrough)"}},
      {{"y", "u delayed by d"}},
      [](const ParameterValues& p) {
        return std::make_unique<VariableTransportDelay>(
            p.scalar("maximum_delay"), p.vector("initial"), checked_buffer(p.scalar("buffer")));
      },
      "t - d - t0: where y leaves its initial value"};
}

void register_transport_delay_blocks(BlockRegistry& registry) {
  registry.add(TransportDelay::type());
  registry.add(VariableTransportDelay::type());
}

}  // namespace blockflow::blocks
