#include "continuous.h"

#include "blockflow/error.h"

namespace blockflow::blocks {

Integrator::Integrator(Eigen::VectorXd initial) : initial_(std::move(initial)) {
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
  declare_output("y");
  declare_sample_time(SampleTime::continuous());
}

void Integrator::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  out[0] = initial_.size() > 1 ? static_cast<int>(initial_.size()) : in[0];
}

void Integrator::configure(Configuration& config) {
  const int w = config.output_width(0);
  if (config.input_width(0) != w) {
    throw BlockError("input 'u' has width " + std::to_string(config.input_width(0)) +
                     ", output 'y' " + std::to_string(w));
  }
  if (initial_.size() != 1 && initial_.size() != w) {
    throw BlockError("initial has " + std::to_string(initial_.size()) + " elements, the signal " +
                     std::to_string(w));
  }
  config.set_continuous_state_size(w);
}

void Integrator::initialize(Context& c) const {
  auto x = c.continuous_state();
  if (initial_.size() == 1) {
    x.setConstant(initial_[0]);
  } else {
    x = initial_;
  }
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
