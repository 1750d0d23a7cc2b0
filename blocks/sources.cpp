#include "sources.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "blockflow/error.h"

namespace blockflow::blocks {
namespace {

// Expands scalars against the longest vector; other lengths must agree. `names`, one per
// value: an empty one is named before any length is compared.
int common_length(std::initializer_list<const Eigen::VectorXd*> values,
                  std::initializer_list<const char*> names) {
  const char* const* name = names.begin();
  for (const Eigen::VectorXd* v : values) {
    if (v->size() == 0) {
      throw BlockError(std::string(*name) + " is empty; give one value, or one per element");
    }
    ++name;
  }
  int n = 1;
  for (const Eigen::VectorXd* v : values) n = std::max(n, static_cast<int>(v->size()));
  for (const Eigen::VectorXd* v : values) {
    if (v->size() != 1 && v->size() != n) {
      std::string all;  // "amplitude, frequency, phase and bias"
      for (const char* const* each = names.begin(); each != names.end(); ++each) {
        if (each != names.begin()) all += each + 1 == names.end() ? " and " : ", ";
        all += *each;
      }
      throw BlockError(all + ": parameters have lengths " + std::to_string(v->size()) + " and " +
                       std::to_string(n) + "; use one length, or scalars");
    }
  }
  return n;
}

double at(const Eigen::VectorXd& v, int i) {
  return v.size() == 1 ? v[0] : v[i];
}

}  // namespace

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
}

}  // namespace blockflow::blocks
