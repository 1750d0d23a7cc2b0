#include "memory_discontinuities.h"

#include "blockflow/error.h"
#include "blockflow/text.h"
#include "elementwise.h"

namespace blockflow::blocks {
namespace {

// The branch an element took at the last major step (0: no step yet).
enum Branch { kNone = 0, kFollows = 1, kRising = 2, kFalling = 3 };

// Backlash's branches.
enum Contact { kNoContact = 0, kFree = 1, kPushedUp = 2, kPushedDown = 3 };

}  // namespace

// --- RateLimiter -------------------------------------------------------------------------

RateLimiter::RateLimiter(Eigen::VectorXd rising, Eigen::VectorXd falling)
    : rising_(std::move(rising)), falling_(std::move(falling)) {
  const int n = common_length({&rising_, &falling_}, {"rising", "falling"});
  for (int i = 0; i < n; ++i) {
    if (!(at(rising_, i) >= 0)) {
      throw BlockError("rising (" + number_text(at(rising_, i)) +
                       ") must be at least 0: the fastest rate at which y may rise");
    }
    if (!(at(falling_, i) <= 0)) {
      throw BlockError("falling (" + number_text(at(falling_, i)) +
                       ") must be at most 0: the fastest (negative) rate at which y may fall");
    }
  }
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void RateLimiter::configure(Configuration& config) {
  const int u = config.input_width(0);
  check_against_input(u, {&rising_, &falling_}, {"rising", "falling"});
  config.set_discrete_state_size(2 + u);
  config.set_updated_at_major_steps();
  config.set_mode_count(u);
  config.set_zero_crossing_count(u);  // limited: the input meeting the ramp again
}

void RateLimiter::output(Context& c) const {
  const auto last = c.discrete_state();
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  const double dt = c.time() - last[1];
  for (int i = 0; i < y.size(); ++i) {
    const double previous = last[2 + i];
    if (last[0] == 0) {  // the first step: nothing to limit against
      y[i] = u[i];
      if (c.major_step()) mode[i] = kFollows;
      continue;
    }
    if (!(dt > 0)) {  // at the last major step again: what it gave there
      y[i] = previous;
      continue;
    }
    int branch = static_cast<int>(mode[i]);
    if (!c.hold_mode() || branch == kNone) {
      const double rate = (u[i] - previous) / dt;
      branch = rate > at(rising_, i) ? kRising : rate < at(falling_, i) ? kFalling : kFollows;
    }
    y[i] = branch == kRising    ? previous + at(rising_, i) * dt
           : branch == kFalling ? previous + at(falling_, i) * dt
                                : u[i];
    if (c.major_step()) mode[i] = branch;
  }
}

void RateLimiter::update(Context& c) const {
  auto last = c.discrete_state();
  last[0] = 1;
  last[1] = c.time();
  last.tail(c.output_width(0)) = c.output(0);
}

void RateLimiter::zero_crossings(Context& c, std::span<double> g) const {
  // Limited, the input meeting the ramp ends the limit; following, the rate is compared at
  // the next major step (the slope of u is not known inside a step).
  const auto last = c.discrete_state();
  const auto u = c.input(0);
  const auto mode = c.modes();
  const double dt = c.time() - last[1];
  for (int i = 0; i < u.size(); ++i) {
    const double previous = last[2 + i];
    const int branch = static_cast<int>(mode[i]);
    g[static_cast<std::size_t>(i)] = branch == kRising    ? u[i] - (previous + at(rising_, i) * dt)
                                     : branch == kFalling ? u[i] - (previous + at(falling_, i) * dt)
                                                          : 1;
  }
}

BlockType RateLimiter::type() {
  using K = ParameterKind;
  return {"RateLimiter",
          "limits the rate of change of its input (Simulink's Rate Limiter): with y_k the output "
          "at the last major step t_k, y = y_k + rising (t - t_k) where (u - y_k) / (t - t_k) "
          "exceeds rising, y_k + falling (t - t_k) where it is below falling, else u; y = u at "
          "the first step. A limit starts at the major step that sees the rate exceeded, and ends "
          "where u meets the ramp (located)",
          {{"rising", K::kVector, "1", "the largest rate of rise, >= 0"},
           {"falling", K::kVector, "-1", "the largest rate of fall, <= 0 (a negative rate)"}},
          {{"u", "any width"}},
          {{"y", "u, rate limited"}},
          [](const ParameterValues& p) {
            return std::make_unique<RateLimiter>(p.vector("rising"), p.vector("falling"));
          },
          "while limited, u minus the ramp y_k + rate (t - t_k)"};
}

// --- Backlash ----------------------------------------------------------------------------

Backlash::Backlash(Eigen::VectorXd width, Eigen::VectorXd initial)
    : width_(std::move(width)), initial_(std::move(initial)) {
  const int n = common_length({&width_, &initial_}, {"width", "initial"});
  for (int i = 0; i < n; ++i) {
    if (!(at(width_, i) >= 0)) {
      throw BlockError("width (" + number_text(at(width_, i)) +
                       ") must be at least 0: the play between the two sides");
    }
  }
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Backlash::configure(Configuration& config) {
  const int u = config.input_width(0);
  check_against_input(u, {&width_, &initial_}, {"width", "initial"});
  config.set_discrete_state_size(1 + u);
  config.set_updated_at_major_steps();
  config.set_mode_count(u);
  config.set_zero_crossing_count(2 * u);  // free: the input reaching either side
}

void Backlash::output(Context& c) const {
  const auto last = c.discrete_state();
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    const double half = at(width_, i) / 2;
    const double previous = last[0] == 0 ? at(initial_, i) : last[1 + i];
    const int contact = previous < u[i] - half   ? kPushedUp
                        : previous > u[i] + half ? kPushedDown
                                                 : kFree;
    // Free at the last major step, it stays free through the step: engaging is located.
    // Pushed, y follows u while u goes on, and holds where u turns back (y is continuous
    // in u, so the turn needs no crossing).
    if (c.hold_mode() && static_cast<int>(mode[i]) == kFree) {
      y[i] = previous;
    } else {
      y[i] = contact == kPushedUp ? u[i] - half : contact == kPushedDown ? u[i] + half : previous;
    }
    if (c.major_step()) mode[i] = contact;
  }
}

void Backlash::update(Context& c) const {
  auto last = c.discrete_state();
  last[0] = 1;
  last.tail(c.output_width(0)) = c.output(0);
}

void Backlash::zero_crossings(Context& c, std::span<double> g) const {
  // The input reaching either side from where y was at the last major step: from free, it
  // engages; pushed against one side (that function 0 there), reaching the other is the
  // reversal through the play.
  const auto last = c.discrete_state();
  const auto u = c.input(0);
  for (int i = 0; i < u.size(); ++i) {
    const double half = at(width_, i) / 2;
    const double previous = last[0] == 0 ? at(initial_, i) : last[1 + i];
    g[2 * static_cast<std::size_t>(i)] = u[i] - half - previous;
    g[2 * static_cast<std::size_t>(i) + 1] = u[i] + half - previous;
  }
}

BlockType Backlash::type() {
  using K = ParameterKind;
  return {
      "Backlash",
      "play between a driving and a driven part (Simulink's Backlash): y holds while u moves "
      "within width/2 of it, and is pushed along, y = u - width/2 or u + width/2, once u reaches "
      "a side. Reaching a side is located; where u turns while pushing, y holds from the "
      "turn on if it lies at a major step (a triangle wave's corner), else from where u "
      "comes back to y's side at the last major step (the input's turn inside a step is not "
      "known to the block)",
      {{"width", K::kVector, "1", "the play, >= 0"},
       {"initial", K::kVector, "0", "y before the first step"}},
      {{"u", "any width"}},
      {{"y", "the driven part's position"}},
      [](const ParameterValues& p) {
        return std::make_unique<Backlash>(p.vector("width"), p.vector("initial"));
      },
      "u - width/2 - y and u + width/2 - y, y at the last major step (the sides)"};
}

void register_memory_discontinuity_blocks(BlockRegistry& registry) {
  registry.add(RateLimiter::type());
  registry.add(Backlash::type());
}

}  // namespace blockflow::blocks
