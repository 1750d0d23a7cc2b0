#include "discontinuities.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include "choice.h"
#include "elementwise.h"

#include "blockflow/error.h"
#include "blockflow/text.h"

namespace blockflow::blocks {
namespace {

double sign_of(double u) {
  return u > 0 ? 1 : u < 0 ? -1 : 0;
}

}  // namespace

// --- DeadZone ----------------------------------------------------------------------------

DeadZone::DeadZone(Eigen::VectorXd lower, Eigen::VectorXd upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  const int n = common_length({&lower_, &upper_}, {"lower", "upper"});
  for (int i = 0; i < n; ++i) {
    if (at(lower_, i) > at(upper_, i)) {
      throw BlockError("lower (" + number_text(at(lower_, i)) + ") is above upper (" +
                       number_text(at(upper_, i)) + ")");
    }
  }
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void DeadZone::configure(Configuration& config) {
  const int u = config.input_width(0);
  check_against_input(u, {&lower_, &upper_}, {"lower", "upper"});
  config.set_mode_count(u);               // per element: -1 below, 0 inside, +1 above
  config.set_zero_crossing_count(2 * u);  // u - lower and u - upper
}

void DeadZone::output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    const double lo = at(lower_, i), hi = at(upper_, i);
    double m = u[i] < lo ? -1 : u[i] > hi ? 1 : 0;
    if (c.hold_mode()) {
      m = mode[i];  // the branch of the last major step, until the crossing is found
    } else if (c.major_step()) {
      mode[i] = m;
    }
    y[i] = m < 0 ? u[i] - lo : m > 0 ? u[i] - hi : 0.0;
  }
}

void DeadZone::zero_crossings(Context& c, std::span<double> g) const {
  const auto u = c.input(0);
  for (int i = 0; i < u.size(); ++i) {
    g[2 * i] = u[i] - at(lower_, i);
    g[2 * i + 1] = u[i] - at(upper_, i);
  }
}

BlockType DeadZone::type() {
  using K = ParameterKind;
  return {"DeadZone",
          "zero inside [lower, upper], the input less the nearer limit outside",
          {{"lower", K::kVector, "-0.5", "start of the dead zone"},
           {"upper", K::kVector, "0.5", "end of the dead zone (not below lower)"}},
          {{"u", "any width"}},
          {{"y", "0 in [lower, upper], u - upper above, u - lower below"}},
          [](const ParameterValues& p) {
            return std::make_unique<DeadZone>(p.vector("lower"), p.vector("upper"));
          },
          "u - lower and u - upper, per element"};
}

// --- Relay -------------------------------------------------------------------------------

namespace {

bool relay_initial(const std::string& text) {
  return choice("initial", text, {"off", "on"}, {{"0", 0}, {"1", 1}}) == 1;
}

}  // namespace

Relay::Relay(Eigen::VectorXd on_threshold, Eigen::VectorXd off_threshold, Eigen::VectorXd on_value,
             Eigen::VectorXd off_value, const std::string& initial)
    : on_threshold_(std::move(on_threshold)),
      off_threshold_(std::move(off_threshold)),
      on_value_(std::move(on_value)),
      off_value_(std::move(off_value)),
      initial_on_(relay_initial(initial)) {
  const int n = common_length({&on_threshold_, &off_threshold_, &on_value_, &off_value_},
                              {"on_threshold", "off_threshold", "on_value", "off_value"});
  for (int i = 0; i < n; ++i) {
    if (at(off_threshold_, i) > at(on_threshold_, i)) {
      throw BlockError("off_threshold (" + number_text(at(off_threshold_, i)) +
                       ") is above on_threshold (" + number_text(at(on_threshold_, i)) + ")");
    }
  }
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Relay::configure(Configuration& config) {
  const int u = config.input_width(0);
  check_against_input(u, {&on_threshold_, &off_threshold_, &on_value_, &off_value_},
                      {"on_threshold", "off_threshold", "on_value", "off_value"});
  config.set_mode_count(u);           // per element: +1 on, -1 off, 0 before the first step
  config.set_zero_crossing_count(u);  // the threshold that would switch it
}

bool Relay::is_on(int i, double u, double mode) const {
  if (u >= at(on_threshold_, i)) return true;  // first: equal thresholds switch on there
  if (u <= at(off_threshold_, i)) return false;
  return mode != 0 ? mode > 0 : initial_on_;
}

void Relay::output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    // Held through a step: the switch happens at the major step that ends it (just past the
    // threshold, where the engine located the crossing).
    const bool on = c.hold_mode() && mode[i] != 0 ? mode[i] > 0 : is_on(i, u[i], mode[i]);
    if (c.major_step()) mode[i] = on ? 1 : -1;
    y[i] = on ? at(on_value_, i) : at(off_value_, i);
  }
}

void Relay::zero_crossings(Context& c, std::span<double> g) const {
  // Only the threshold that would switch it: off, the input rising to on_threshold; on,
  // falling to off_threshold. Crossing the other one changes nothing, so ends no step.
  const auto u = c.input(0);
  const auto mode = c.modes();
  for (int i = 0; i < u.size(); ++i) {
    const bool on = mode[i] != 0 ? mode[i] > 0 : initial_on_;
    g[i] = u[i] - (on ? at(off_threshold_, i) : at(on_threshold_, i));
  }
}

BlockType Relay::type() {
  using K = ParameterKind;
  return {"Relay",
          "a switch with hysteresis: on at u >= on_threshold, off at u <= off_threshold",
          {{"on_threshold", K::kVector, "0", "switches on when u rises to it"},
           {"off_threshold", K::kVector, "0",
            "switches off when u falls to it (not above "
            "on_threshold; equal: on at u >= it, else off)"},
           {"on_value", K::kVector, "1", "output when on"},
           {"off_value", K::kVector, "0", "output when off"},
           {"initial", K::kText, "off",
            "on or off (or 1 or 0): the state while u starts between the thresholds "
            "(Simulink's Relay has no such parameter)"}},
          {{"u", "any width"}},
          {{"y", "on_value or off_value, per element"}},
          [](const ParameterValues& p) {
            return std::make_unique<Relay>(p.vector("on_threshold"), p.vector("off_threshold"),
                                           p.vector("on_value"), p.vector("off_value"),
                                           p.text("initial"));
          },
          "u minus the threshold that would switch it (on_threshold while off, off_threshold while "
          "on)"};
}

// --- Quantizer ---------------------------------------------------------------------------

Quantizer::Quantizer(double interval) : interval_(interval) {
  if (!(interval > 0) || !std::isfinite(interval)) {
    throw BlockError("interval must be positive and finite (got " + number_text(interval) + ")");
  }
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Quantizer::configure(Configuration& config) {
  const int u = config.input_width(0);
  config.set_mode_count(u);               // per element: the level k, y = interval * k
  config.set_zero_crossing_count(2 * u);  // the half-steps below and above level k
}

void Quantizer::output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    double k = std::round(u[i] / interval_) + 0.0;  // + 0.0: level -0 is 0
    if (c.hold_mode()) {
      k = mode[i];
    } else if (c.major_step()) {
      mode[i] = k;
    }
    y[i] = interval_ * k;
  }
}

void Quantizer::zero_crossings(Context& c, std::span<double> g) const {
  const auto u = c.input(0);
  const auto mode = c.modes();
  for (int i = 0; i < u.size(); ++i) {
    g[2 * i] = u[i] - interval_ * (mode[i] - 0.5);
    g[2 * i + 1] = u[i] - interval_ * (mode[i] + 0.5);
  }
}

BlockType Quantizer::type() {
  using K = ParameterKind;
  return {
      "Quantizer",
      "rounds its input to a multiple of interval, element-wise",
      {{"interval", K::kScalar, "0.5", "quantization interval (positive)"}},
      {{"u", "any width"}},
      {{"y", "interval * round(u / interval), halves rounded away from zero"}},
      [](const ParameterValues& p) { return std::make_unique<Quantizer>(p.scalar("interval")); },
      "u minus the half-steps either side of the level it holds, per element"};
}

// --- CoulombViscousFriction --------------------------------------------------------------

CoulombViscousFriction::CoulombViscousFriction(Eigen::VectorXd coulomb, Eigen::VectorXd viscous)
    : coulomb_(std::move(coulomb)), viscous_(std::move(viscous)) {
  common_length({&coulomb_, &viscous_}, {"coulomb", "viscous"});
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void CoulombViscousFriction::infer_output_widths(std::span<const int> in,
                                                 std::span<int> out) const {
  // As Simulink's: vector gains widen a scalar input.
  if (in[0] == kInheritedWidth) return;
  out[0] = std::max({in[0], static_cast<int>(coulomb_.size()), static_cast<int>(viscous_.size())});
}

void CoulombViscousFriction::configure(Configuration& config) {
  const int y = config.output_width(0), u = config.input_width(0);
  for (const auto& [v, name] : {std::pair{&coulomb_, "coulomb"}, std::pair{&viscous_, "viscous"}}) {
    if (v->size() != 1 && v->size() != y) {
      throw BlockError("input 'u' has width " + std::to_string(u) + ", but " + name + " has " +
                       std::to_string(v->size()) + " elements");
    }
  }
  if (u != 1 && u != y) {
    throw BlockError("input 'u' has width " + std::to_string(u) + ", but the parameters have " +
                     std::to_string(y) + " elements");
  }
  config.set_mode_count(y);           // sign(u) per element
  config.set_zero_crossing_count(y);  // at u = 0
}

void CoulombViscousFriction::output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    const double v = at(u, i), fc = at(coulomb_, i), k = at(viscous_, i);
    if (c.hold_mode() && mode[i] != 0) {  // from exactly 0 the sign is whatever u takes
      y[i] = mode[i] * fc + k * v;        // smooth through the step
      continue;
    }
    const double s = sign_of(v);
    if (c.major_step()) mode[i] = s;
    y[i] = s * (fc + k * std::abs(v)) + 0.0;  // + 0.0: no negative zero at u = 0
  }
}

void CoulombViscousFriction::zero_crossings(Context& c, std::span<double> g) const {
  const auto u = c.input(0);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = at(u, static_cast<int>(i));
}

BlockType CoulombViscousFriction::type() {
  using K = ParameterKind;
  return {"CoulombViscousFriction",
          "Coulomb and viscous friction: y = sign(u) * (coulomb + viscous * |u|)",
          {{"coulomb", K::kVector, "1", "Coulomb friction, the offset at u = 0+"},
           {"viscous", K::kVector, "1", "viscous friction coefficient, the slope"}},
          {{"u", "any width (a velocity); vector parameters widen a scalar"}},
          {{"y", "the friction, 0 at u = 0 (sign(0) = 0)"}},
          [](const ParameterValues& p) {
            return std::make_unique<CoulombViscousFriction>(p.vector("coulomb"),
                                                            p.vector("viscous"));
          },
          "u, per element (the jump at 0)"};
}

// --- MinMax ------------------------------------------------------------------------------

namespace {

bool minmax_function(const std::string& text) {
  return choice("function", text, {"min", "max"}) == 1;
}

int minmax_inputs(double inputs) {
  if (!(inputs >= 1 && inputs <= kMaxPorts) || inputs != std::floor(inputs)) {
    throw BlockError("inputs must be a whole number from 1 to " + std::to_string(kMaxPorts) +
                     " (got " + number_text(inputs) + ")");
  }
  return static_cast<int>(inputs);
}

}  // namespace

MinMax::MinMax(const std::string& function, double inputs)
    : max_(minmax_function(function)), inputs_(minmax_inputs(inputs)) {
  for (int i = 0; i < inputs_; ++i) declare_input(std::to_string(i + 1));
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void MinMax::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  if (inputs_ == 1) {
    out[0] = 1;  // over the elements of its one input
    return;
  }
  Block::infer_output_widths(in, out);
}

void MinMax::configure(Configuration& config) {
  if (inputs_ > 1) Block::configure(config);  // equal widths, or scalars
  const int y = config.output_width(0);
  const int n = inputs_ > 1 ? inputs_ : config.input_width(0);
  // Per output element: which candidate it selected at the last major step, plus 1; 0 when
  // candidates tied there (nothing is held: the selection is made at each stage).
  config.set_mode_count(y);
  // Per output element and candidate: how far it is from overtaking the selected one.
  config.set_zero_crossing_count(y * n);
}

int MinMax::candidates(const Context& c) const {
  return inputs_ > 1 ? inputs_ : c.input_width(0);
}

double MinMax::candidate(const Context& c, int j, int i) const {
  if (inputs_ == 1) return c.input(0)[j];
  return at(c.input(j), i);
}

void MinMax::output(Context& c) const {
  auto y = c.output(0);
  auto mode = c.modes();
  const int n = candidates(c);
  for (int i = 0; i < y.size(); ++i) {
    if (c.hold_mode() && mode[i] != 0) {
      y[i] = candidate(c, static_cast<int>(mode[i]) - 1, i);
      continue;
    }
    int best = 0;
    double value = candidate(c, 0, i);
    bool tie = false;
    for (int j = 1; j < n; ++j) {
      const double v = candidate(c, j, i);
      if (max_ ? v > value : v < value) {
        best = j;
        value = v;
        tie = false;
      } else if (v == value) {
        tie = true;
      }
    }
    if (c.major_step()) mode[i] = tie ? 0 : best + 1;
    y[i] = value;
  }
}

void MinMax::zero_crossings(Context& c, std::span<double> g) const {
  const auto mode = c.modes();
  const int n = candidates(c);
  for (int i = 0; i < mode.size(); ++i) {
    const int selected = static_cast<int>(mode[i]) - 1;
    const double chosen = selected >= 0 ? candidate(c, selected, i) : 0.0;
    for (int j = 0; j < n; ++j) {
      double& each = g[static_cast<std::size_t>(i * n + j)];
      if (selected < 0 || j == selected) {
        each = 1;  // never crosses
      } else {
        const double v = candidate(c, j, i);
        each = max_ ? chosen - v : v - chosen;  // < 0 once candidate j overtakes
      }
    }
  }
}

BlockType MinMax::type() {
  using K = ParameterKind;
  return {"MinMax",
          "the minimum or maximum of its inputs element-wise, or of one input's elements",
          {{"function", K::kText, "min", "min or max"},
           {"inputs", K::kScalar, "1", "number of input ports; 1: over the elements of input 1"}},
          {{"1, 2, ...", "one per input; equal widths, or scalars"}},
          {{"y", "the min or max; with one input, a scalar"}},
          [](const ParameterValues& p) {
            return std::make_unique<MinMax>(p.text("function"), p.scalar("inputs"));
          },
          "each other candidate minus the one selected"};
}

void register_discontinuity_blocks(BlockRegistry& registry) {
  registry.add(DeadZone::type());
  registry.add(Relay::type());
  registry.add(Quantizer::type());
  registry.add(CoulombViscousFriction::type());
  registry.add(MinMax::type());
}

}  // namespace blockflow::blocks
