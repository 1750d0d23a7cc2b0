#include "continuous.h"

#include "blockflow/error.h"

namespace blockflow::blocks {

Integrator::Integrator(Eigen::VectorXd initial) : initial_(std::move(initial)) {
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
  declare_state_output("y", 0);  // y = x
  declare_sample_time(SampleTime::continuous());
}

void Integrator::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  out[0] = initial_.width_or(in[0]);
}

void Integrator::configure(Configuration& config) {
  config.set_continuous_state_size(initial_.check(config));
  scalar_ = config.continuous_state_size() == 1 && config.input_width(0) == 1;
}

void Integrator::initialize(InitialContext& c) const {
  initial_.fill(c.continuous_state());
}

// Out of line, so that the scalar path in derivatives() needs no stack frame.
[[gnu::noinline]] void Integrator::general_derivatives(Context& c) const {
  c.derivatives() = c.input(0);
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

void register_continuous_blocks(BlockRegistry& registry) {
  registry.add(
      {"Integrator",
       "integrates its input: dx/dt = u, y = x",
       {{"initial", ParameterKind::kVector, "0", "x(0)"}},
       {{"u", "any width (no direct feedthrough)"}},
       {{"y", "the state x"}},
       [](const ParameterValues& p) { return std::make_unique<Integrator>(p.vector("initial")); }});
  registry.add(Derivative::type());
}

}  // namespace blockflow::blocks
