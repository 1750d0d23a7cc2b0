#include "discrete.h"

#include "blockflow/error.h"

namespace blockflow::blocks {
UnitDelay::UnitDelay(SampleTime sample_time, Eigen::VectorXd initial)
    : initial_(std::move(initial)) {
  declare_input("u", kInheritedWidth, Feedthrough::kNone);
  declare_output("y");
  declare_sample_time(sample_time);
}

void UnitDelay::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  // A vector initial value fixes the width, which lets a delay start a feedback loop.
  out[0] = initial_.size() > 1 ? static_cast<int>(initial_.size()) : in[0];
}

void UnitDelay::configure(Configuration& config) {
  const int w = config.output_width(0);
  if (config.input_width(0) != w) {
    throw BlockError("input 'u' has width " + std::to_string(config.input_width(0)) +
                     ", output 'y' " + std::to_string(w));
  }
  if (initial_.size() != 1 && initial_.size() != w) {
    throw BlockError("initial has " + std::to_string(initial_.size()) + " elements, the signal " +
                     std::to_string(w));
  }
  config.set_discrete_state_size(w);
}

void UnitDelay::initialize(Context& c) const {
  auto x = c.discrete_state();
  if (initial_.size() == 1) {
    x.setConstant(initial_[0]);
  } else {
    x = initial_;
  }
}

ZeroOrderHold::ZeroOrderHold(SampleTime sample_time) {
  declare_input("u");
  declare_output("y");
  declare_sample_time(sample_time);
}

void register_discrete_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add({"UnitDelay",
                "delays its input by one sample: y(k) = u(k-1)",
                {{"sample_time", K::kVector, std::nullopt, "period [s], or PERIOD, OFFSET"},
                 {"initial", K::kVector, "0", "y(0)"}},
                {{"u", "any width (no direct feedthrough)"}},
                {{"y", "the input one sample ago"}},
                [](const ParameterValues& p) {
                  return std::make_unique<UnitDelay>(SampleTime::periodic(p.vector("sample_time")),
                                                     p.vector("initial"));
                }});
  registry.add({"ZeroOrderHold",
                "samples its input at each hit and holds it",
                {{"sample_time", K::kVector, std::nullopt, "period [s], or PERIOD, OFFSET"}},
                {{"u", "any width"}},
                {{"y", "the held sample"}},
                [](const ParameterValues& p) {
                  return std::make_unique<ZeroOrderHold>(
                      SampleTime::periodic(p.vector("sample_time")));
                }});
}

}  // namespace blockflow::blocks
