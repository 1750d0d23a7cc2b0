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

void register_continuous_blocks(BlockRegistry& registry) {
  registry.add(
      {"Integrator",
       "integrates its input: dx/dt = u, y = x",
       {{"initial", ParameterKind::kVector, "0", "x(0)"}},
       {{"u", "any width (no direct feedthrough)"}},
       {{"y", "the state x"}},
       [](const ParameterValues& p) { return std::make_unique<Integrator>(p.vector("initial")); }});
}

}  // namespace blockflow::blocks
