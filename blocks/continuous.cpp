#include "continuous.h"

#include "blockflow/error.h"

namespace blockflow::blocks {

Integrator::Integrator(Eigen::VectorXd initial, bool state_port) : initial_(std::move(initial)) {
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
  declare_state_output("y", 0);  // y = x
  if (state_port) declare_state_output("state", 0);
  declare_sample_time(SampleTime::continuous());
}

void Integrator::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  for (int& w : out) w = initial_.width_or(in[0]);
}

void Integrator::configure(Configuration& config) {
  config.set_continuous_state_size(initial_.check(config));
  scalar_ = config.continuous_state_size() == 1 && config.input_width(0) == 1;
  config.set_supplies_jacobian();
}

void Integrator::initialize(InitialContext& c) const {
  initial_.fill(c.continuous_state());
}

// Out of line, so that the scalar path in derivatives() needs no stack frame.
[[gnu::noinline]] void Integrator::general_derivatives(Context& c) const {
  c.derivatives() = c.input(0);
}

bool Integrator::jacobian(const Context& c, BlockJacobian& jacobian) const {
  for (int i = 0; i < c.input_width(0); ++i) jacobian.derivative_by_input(i, 0, i, 1);
  return true;
}

// --- IntegratorWithEvents ----------------------------------------------------------------

IntegratorWithEvents::IntegratorWithEvents(Eigen::VectorXd initial, Limits limits, ResetEdge edge,
                                           bool external_initial, Ports ports)
    : initial_(std::move(initial)),
      limits_(std::move(limits)),
      edge_(edge),
      has_saturation_port_(ports.saturation) {
  // reset() reads `reset`, `x0` and u after every output of the instant: no feedthrough.
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
  if (edge_ != ResetEdge::kNone)
    reset_port_ = declare_input("reset", kInheritedWidth, Feedthrough::kNone);
  if (external_initial) x0_port_ = declare_input("x0", kInheritedWidth, Feedthrough::kNone);
  declare_state_output("y", 0);
  if (ports.saturation) declare_output("saturation", kInheritedWidth, DependsOn::nothing());
  if (ports.state) declare_state_output("state", 0);
  declare_sample_time(SampleTime::continuous());
}

void IntegratorWithEvents::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  for (int& w : out) w = initial_.width_or(in[0]);
}

void IntegratorWithEvents::configure(Configuration& config) {
  width_ = initial_.check(config);
  limits_.check(width_, "input 'u'");
  check_reset_widths(*this, config, reset_port_, x0_port_, width_);
  reset_width_ = reset_port_ >= 0 ? config.input_width(reset_port_) : 0;
  const int limit_modes = limits_.any() ? width_ : 0;
  config.set_continuous_state_size(width_);
  config.set_mode_count(limit_modes + reset_width_);
  config.set_zero_crossing_count((limits_.has_lower() + limits_.has_upper()) * width_ +
                                 reset_width_);
  config.set_resets_state();
}

void IntegratorWithEvents::initialize(InitialContext& c) const {
  auto x = c.continuous_state();
  initial_.fill(x);
  for (int i = 0; i < width_; ++i) x[i] = limits_.clamp(x[i], i);
}

// Called only with the saturation port (y and state are the state itself).
void IntegratorWithEvents::output(Context& c) const {
  c.output(1) = c.modes().head(width_);
}

void IntegratorWithEvents::derivatives(Context& c) const {
  auto dx = c.derivatives();
  const auto u = c.input(0);
  const auto held = c.modes();
  for (int i = 0; i < width_; ++i) {
    double slope = u[i];
    if (limits_.any() && held[i] != 0) {
      // Kept for the whole step where crossings are located (the crossing of u ends it),
      // and at a step's first stage (the major step's mode); else (a fixed step's later
      // stages) only while u pushes into it.
      if (c.hold_mode() || c.major_step() || (held[i] > 0 ? u[i] > 0 : u[i] < 0)) slope = 0;
    }
    dx[i] = slope;
  }
  if (edge_ == ResetEdge::kLevel) {
    const auto r = c.input(reset_port_);
    for (int i = 0; i < width_; ++i) {
      if (r[reset_width_ == 1 ? 0 : i] != 0) dx[i] = 0;  // held at the reset value
    }
  }
}

void IntegratorWithEvents::zero_crossings(Context& c, std::span<double> g) const {
  std::size_t k = 0;
  if (limits_.any()) {
    const auto x = c.continuous_state();
    const auto u = c.input(0);
    const auto held = c.modes();
    // At a limit, u (it turns back); free, the distance to the limit.
    for (int i = 0; i < width_; ++i) {
      if (limits_.has_upper()) g[k++] = held[i] > 0 ? u[i] : x[i] - limits_.upper(i);
      if (limits_.has_lower()) g[k++] = held[i] < 0 ? u[i] : x[i] - limits_.lower(i);
    }
  }
  // The reset signal both ways, whatever the edge: a ball's height rising back through 0
  // after a bounce must end a step (and show at a major step) before it can fall again.
  if (reset_port_ >= 0) {
    const auto r = c.input(reset_port_);
    for (int j = 0; j < reset_width_; ++j) g[k++] = r[j];
  }
}

bool IntegratorWithEvents::reset(ResetContext& c) const {
  auto x = c.continuous_state();
  auto modes = c.modes();
  const int limit_modes = limits_.any() ? width_ : 0;
  bool changed = false;
  auto set = [&](int i, double value) {
    value = limits_.clamp(value, i);
    if (x[i] != value) changed = true;
    x[i] = value;
  };
  if (reset_port_ >= 0) {
    const auto r = c.input(reset_port_);
    for (int j = 0; j < reset_width_; ++j) {
      double& seen = modes[limit_modes + j];
      // A level reset sets x where it begins and holds it there (derivatives()), so that a
      // moving x0 does not make every major step an event.
      const bool due = edge_ == ResetEdge::kLevel ? ResetMemory::level_begins(seen, r[j])
                                                  : ResetMemory::due(edge_, seen, r[j]);
      seen = ResetMemory::remember(r[j]);
      if (!due) continue;
      for (int i = reset_width_ == 1 ? 0 : j; i < (reset_width_ == 1 ? width_ : j + 1); ++i) {
        if (x0_port_ >= 0) {
          const auto x0 = c.input(x0_port_);
          set(i, x0[x0.size() == 1 ? 0 : i]);
        } else {
          set(i, initial_.value(i));
        }
      }
    }
  }
  // Held at a limit while the input pushes into it, free once it turns back or a reset moved
  // the state off it; a state just past its limit (the step ended past the crossing) is put
  // on it.
  const auto u = c.input(0);
  bool switched = false;
  for (int i = 0; i < limit_modes; ++i) {
    double held = modes[i];
    if (held > 0 && (u[i] < 0 || x[i] < limits_.upper(i))) held = 0;
    if (held < 0 && (u[i] > 0 || x[i] > limits_.lower(i))) held = 0;
    if (held == 0 && x[i] >= limits_.upper(i) && u[i] >= 0) held = 1;
    if (held == 0 && x[i] <= limits_.lower(i) && u[i] <= 0) held = -1;
    switched |= held != modes[i];
    modes[i] = held;
    set(i, x[i]);  // clamped
  }
  // A new limit shows in the saturation output: an event as much as a new state.
  return changed || (switched && has_saturation_port_);
}

// --- Derivative --------------------------------------------------------------------------

Derivative::Derivative() {
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::continuous());
}

void Derivative::configure(Configuration& config) {
  config.set_discrete_state_size(2 + 2 * config.input_width(0));
  config.set_updated_at_major_steps();
}

void Derivative::output(Context& c) const {
  const auto last = c.discrete_state();
  const int n = c.input_width(0);
  const double dt = c.time() - last[1];
  // At the first step, and at the last major step again: what was given there.
  if (last[0] == 0 || !(dt > 0)) {
    c.output(0) = last.segment(2 + n, n);
    return;
  }
  c.output(0) = (c.input(0) - last.segment(2, n)) / dt;
}

void Derivative::update(Context& c) const {
  auto last = c.discrete_state();
  const int n = c.input_width(0);
  last[0] = 1;
  last[1] = c.time();
  last.segment(2, n) = c.input(0);
  last.segment(2 + n, n) = c.output(0);
}

BlockType Derivative::type() {
  return {"Derivative",
          "du/dt as Simulink's Derivative computes it: the difference quotient since the last "
          "major step, (u(t) - u(t_k)) / (t - t_k); at a major step that of the last two, 0 at "
          "the first. It follows the solver's steps, and amplifies noise: in a loop prefer a "
          "filtered derivative (a TransferFunction s/(T s + 1), or the PID's N)",
          {},
          {{"u", "any width (direct feedthrough)"}},
          {{"y", "the difference quotient, per element"}},
          [](const ParameterValues&) { return std::make_unique<Derivative>(); }};
}

namespace {

bool on_or_off(const ParameterValues& p, const char* name) {
  const std::string text = p.text(name);
  if (text != "on" && text != "off") {
    throw BlockError(std::string(name) + " is on or off, not '" + text + "'");
  }
  return text == "on";
}

std::unique_ptr<Block> make_integrator(const ParameterValues& p) {
  const ResetEdge edge = reset_edge(p.text("reset"));
  const bool external = external_initial_source(p.text("initial_source"), edge);
  Limits limits(p.vector("lower"), p.vector("upper"));
  const IntegratorWithEvents::Ports ports{on_or_off(p, "saturation_port"),
                                          on_or_off(p, "state_port")};
  if (ports.saturation && !limits.any()) {
    throw BlockError("saturation_port=\"on\" needs a limit (lower or upper)");
  }
  if (!limits.any() && edge == ResetEdge::kNone) {
    return std::make_unique<Integrator>(p.vector("initial"), ports.state);
  }
  return std::make_unique<IntegratorWithEvents>(p.vector("initial"), std::move(limits), edge,
                                                external, ports);
}

}  // namespace

void register_continuous_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add(
      {"Integrator",
       "integrates its input: dx/dt = u, y = x; optionally limited, and reset on the edges of "
       "an input (Simulink's Integrator; events: docs/events.md)",
       {{"initial", K::kVector, "0", "x(0), one value or one per element; the reset value"},
        {"lower", K::kVector, "",
         "lower limit of the state (empty: none): x stops there and leaves it when u turns "
         "positive"},
        {"upper", K::kVector, "", "upper limit of the state (empty: none)"},
        {"reset", K::kText, "none",
         "none, or when input `reset` resets x: rising, falling or either (its edges, "
         "Simulink's: through zero counts), level (set where it becomes non-zero, held while it "
         "stays so)"},
        {"initial_source", K::kText, "internal",
         "internal: x is reset to `initial`; external: to input `x0` (x(0) is still "
         "`initial`)"},
        {"saturation_port", K::kText, "off", "on: output `saturation` (needs a limit)"},
        {"state_port", K::kText, "off", "on: output `state`"}},
       {{"u", "any width (no direct feedthrough)"},
        {"reset", "(reset other than none) one value, or one per element: resets those"},
        {"x0", "(initial_source external) the reset value, read at the reset"}},
       {{"y", "the state x"},
        {"saturation", "(saturation_port on) -1 at the lower limit, +1 at the upper, else 0"},
        {"state",
         "(state_port on) x as well: neither output reads x0 at the instant of a reset (the row "
         "before it shows the old x, the row after it the new), so a reset value "
         "computed from y or state makes no algebraic loop"}},
       make_integrator,
       "with limits: x - upper and x - lower (u while held); with a reset: the reset input"});
  registry.add(Derivative::type());
}

}  // namespace blockflow::blocks
