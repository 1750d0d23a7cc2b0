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
  out[0] = initial_.width_or(in[0]);
}

void UnitDelay::configure(Configuration& config) {
  config.set_discrete_state_size(initial_.check(config));
}

void UnitDelay::initialize(InitialContext& c) const {
  initial_.fill(c.discrete_state());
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
