// The example block of docs/writing-blocks.md, compiled and run by the tests so that the
// documentation stays true. A block outside blocks/, registered through the same call.
#include <memory>
#include <optional>

#include "blockflow/error.h"
#include "blockflow/registry.h"

class FirstOrderLag final : public blockflow::Block {
 public:
  // <block type="FirstOrderLag" name="lag" tau="0.1" initial="0"/>
  FirstOrderLag(double tau, double initial) : tau_(tau), initial_(initial) {
    if (!(tau > 0)) throw blockflow::BlockError("tau must be positive");
    declare_input("u", 1, blockflow::Feedthrough::kNone);  // y depends on the state only
    declare_output("y", 1);
    declare_sample_time(blockflow::SampleTime::continuous());
  }
  void configure(blockflow::Configuration& config) override {
    config.set_continuous_state_size(1);
    config.set_supplies_jacobian();  // jacobian() below
  }
  void initialize(blockflow::InitialContext& c) const override {
    c.continuous_state()[0] = initial_;
  }
  void output(blockflow::Context& c) const override { c.output_value(0) = c.continuous_state()[0]; }
  void derivatives(blockflow::Context& c) const override {
    c.derivatives()[0] = (c.input_value(0) - c.continuous_state()[0]) / tau_;
  }
  // Its partial derivatives, for the stiff solvers: d(x')/dx, d(x')/du, dy/dx.
  bool jacobian(const blockflow::Context&, blockflow::BlockJacobian& j) const override {
    j.derivative_by_state(0, 0, -1 / tau_);
    j.derivative_by_input(0, 0, 0, 1 / tau_);
    j.output_by_state(0, 0, 0, 1);
    return true;
  }

 private:
  double tau_, initial_;
};

void register_lag(blockflow::BlockRegistry& registry) {
  using blockflow::ParameterKind;
  registry.add({"FirstOrderLag",
                "y' = (u - y)/tau",
                {{"tau", ParameterKind::kScalar, std::nullopt, "time constant [s]"},
                 {"initial", ParameterKind::kScalar, "0", "y(0)"}},
                {{"u", "scalar"}},
                {{"y", "the lagged input"}},
                [](const blockflow::ParameterValues& p) {
                  return std::make_unique<FirstOrderLag>(p.scalar("tau"), p.scalar("initial"));
                }});
}
