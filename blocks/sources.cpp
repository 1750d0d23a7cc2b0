#include "sources.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include "elementwise.h"

#include "blockflow/error.h"
#include "blockflow/text.h"

namespace blockflow::blocks {

namespace {}  // namespace

Constant::Constant(Eigen::VectorXd value) : value_(std::move(value)) {
  declare_output("y", common_length({&value_}, {"value"}));
  declare_sample_time(SampleTime::constant());
}

void Constant::output(Context& c) const {
  c.output(0) = value_;
}

Step::Step(double time, Eigen::VectorXd before, Eigen::VectorXd after)
    : time_(time), before_(std::move(before)), after_(std::move(after)) {
  declare_output("y", common_length({&before_, &after_}, {"before", "after"}));
  declare_sample_time(SampleTime::continuous());
}

void Step::configure(Configuration& config) {
  config.set_mode_count(1);           // 0 before the step, 1 after
  config.set_zero_crossing_count(1);  // at t = time
}

void Step::output(Context& c) const {
  double& stepped = c.modes()[0];
  // A solver's stage at the step time itself belongs to the step that ends there: it sees
  // the value before (a fixed-step method keeps its order when the time is a grid point).
  bool after = c.major_step() ? c.time() >= time_ : c.time() > time_;
  if (c.hold_mode()) {
    after = stepped != 0;
  } else if (c.major_step()) {
    stepped = after ? 1 : 0;
  }
  const Eigen::VectorXd& v = after ? after_ : before_;
  auto y = c.output(0);
  for (int i = 0; i < y.size(); ++i) y[i] = at(v, i);
}

Sine::Sine(Eigen::VectorXd amplitude, Eigen::VectorXd frequency, Eigen::VectorXd phase,
           Eigen::VectorXd bias)
    : amplitude_(std::move(amplitude)),
      omega_(2 * std::numbers::pi * frequency),
      phase_(std::move(phase)),
      bias_(std::move(bias)) {
  declare_output("y", common_length({&amplitude_, &omega_, &phase_, &bias_},
                                    {"amplitude", "frequency", "phase", "bias"}));
  declare_sample_time(SampleTime::continuous());
}

void Sine::output(Context& c) const {
  const double t = c.time();
  auto y = c.output(0);
  for (int i = 0; i < y.size(); ++i) {
    y[i] = at(amplitude_, i) * std::sin(at(omega_, i) * t + at(phase_, i)) + at(bias_, i);
  }
}

void Step::zero_crossings(Context& c, std::span<double> g) const {
  g[0] = c.time() - time_;
}

Clock::Clock() {
  declare_output("t", 1);
  declare_sample_time(SampleTime::continuous());
}

Ramp::Ramp(Eigen::VectorXd slope, Eigen::VectorXd start, Eigen::VectorXd initial)
    : slope_(std::move(slope)), start_(std::move(start)), initial_(std::move(initial)) {
  declare_output("y", common_length({&slope_, &start_, &initial_}, {"slope", "start", "initial"}));
  declare_sample_time(SampleTime::continuous());
}

void Ramp::configure(Configuration& config) {
  // Per element, as Step's: mode 0 before its start, 1 after; a crossing at t = start, so
  // that an error-controlled solver integrates each side's polynomial and ends a step on
  // the kink instead of stepping across it.
  config.set_mode_count(config.output_width(0));
  config.set_zero_crossing_count(config.output_width(0));
}

void Ramp::output(Context& c) const {
  const double t = c.time();
  auto modes = c.modes();
  auto y = c.output(0);
  for (int i = 0; i < y.size(); ++i) {
    const double start = at(start_, i);
    // The value is continuous at the start, so a stage there may see either side; as
    // Step's, it belongs to the step ending there.
    bool after = c.major_step() ? t >= start : t > start;
    if (c.hold_mode()) {
      after = modes[i] != 0;
    } else if (c.major_step()) {
      modes[i] = after ? 1 : 0;
    }
    y[i] = at(initial_, i) + (after ? at(slope_, i) * (t - start) : 0.0);
  }
}

void Ramp::zero_crossings(Context& c, std::span<double> g) const {
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = c.time() - at(start_, static_cast<int>(i));
}

Chirp::Chirp(Eigen::VectorXd amplitude, Eigen::VectorXd f0, Eigen::VectorXd f1,
             Eigen::VectorXd duration)
    : amplitude_(std::move(amplitude)), f0_(std::move(f0)) {
  const int n =
      common_length({&amplitude_, &f0_, &f1, &duration}, {"amplitude", "f0", "f1", "duration"});
  for (double d : duration) {
    if (!(d > 0) || !std::isfinite(d)) {
      throw BlockError("duration must be positive and finite, not " + number_text(d));
    }
  }
  rate_.resize(n);
  for (int i = 0; i < n; ++i) rate_[i] = (at(f1, i) - at(f0_, i)) / (2 * at(duration, i));
  declare_output("y", n);
  declare_sample_time(SampleTime::continuous());
}

void Chirp::output(Context& c) const {
  const double t = c.time();
  auto y = c.output(0);
  for (int i = 0; i < y.size(); ++i) {
    // The phase in cycles, reduced to [0, 1) before the sine: exact (fmod is), so that
    // sin's argument stays small however long the sweep runs.
    const double cycles = std::fmod((at(f0_, i) + rate_[i] * t) * t, 1.0);
    y[i] = at(amplitude_, i) * std::sin(2 * std::numbers::pi * cycles);
  }
}

void register_source_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add(
      {"Constant",
       "a constant value (scalar or vector)",
       {{"value", K::kVector, "1", "the output value"}},
       {},
       {{"y", "the value; width = its length"}},
       [](const ParameterValues& p) { return std::make_unique<Constant>(p.vector("value")); }});
  registry.add({"Step",
                "steps from 'before' to 'after' at 'time'",
                {{"time", K::kScalar, "1", "step time [s]"},
                 {"before", K::kVector, "0", "output before the step"},
                 {"after", K::kVector, "1", "output from the step on"}},
                {},
                {{"y", "the step"}},
                [](const ParameterValues& p) {
                  return std::make_unique<Step>(p.scalar("time"), p.vector("before"),
                                                p.vector("after"));
                },
                "t - time"});
  registry.add({"Sine",
                "amplitude*sin(2*pi*frequency*t + phase) + bias",
                {{"amplitude", K::kVector, "1", "amplitude"},
                 {"frequency", K::kVector, "1", "frequency [Hz]"},
                 {"phase", K::kVector, "0", "phase [rad]"},
                 {"bias", K::kVector, "0", "offset added to the wave"}},
                {},
                {{"y", "the wave"}},
                [](const ParameterValues& p) {
                  return std::make_unique<Sine>(p.vector("amplitude"), p.vector("frequency"),
                                                p.vector("phase"), p.vector("bias"));
                }});
  registry.add(
      {"Clock", "the simulation time", {}, {}, {{"t", "time [s]"}}, [](const ParameterValues&) {
         return std::make_unique<Clock>();
       }});
  registry.add({"Ramp",
                "initial, then from 'start' on initial + slope*(t - start) (as Simulink's Ramp)",
                {{"slope", K::kVector, "1", "rate of change from the start on [1/s]"},
                 {"start", K::kVector, "0", "start time [s]"},
                 {"initial", K::kVector, "0", "output before the start"}},
                {},
                {{"y", "the ramp"}},
                [](const ParameterValues& p) {
                  return std::make_unique<Ramp>(p.vector("slope"), p.vector("start"),
                                                p.vector("initial"));
                },
                "t - start, per element"});
  registry.add(
      {"Chirp",
       "amplitude*sin(2*pi*(f0*t + (f1 - f0)/(2*duration)*t^2)): a linear sweep from f0 at "
       "t = 0 to f1 at t = duration, sweeping on at the same rate after it (as Simulink's "
       "Chirp Signal, with an amplitude)",
       {{"amplitude", K::kVector, "1", "amplitude"},
        {"f0", K::kVector, "0.1", "frequency at t = 0 [Hz]"},
        {"f1", K::kVector, "1", "frequency at t = duration [Hz]"},
        {"duration", K::kVector, "100", "time the sweep takes from f0 to f1 [s]; positive"}},
       {},
       {{"y", "the sweep"}},
       [](const ParameterValues& p) {
         return std::make_unique<Chirp>(p.vector("amplitude"), p.vector("f0"), p.vector("f1"),
                                        p.vector("duration"));
       }});
}

}  // namespace blockflow::blocks
