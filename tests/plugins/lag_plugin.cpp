// A first-order lag, x' = k (u - x), y = x, with its partial derivatives: the same
// arithmetic as the built-in Sum, Gain and Integrator wired as one, so the two give the
// same numbers to the last bit. Built by the tests with the project's compiler and, apart,
// with clang (tests/plugin_compilers_test.sh).
#include <blockflow/plugin.h>

#include <memory>

namespace {

class PluginLag final : public blockflow::Block {
 public:
  PluginLag(double k, double x0) : k_(k), x0_(x0) {
    if (!(k > 0)) throw blockflow::BlockError("k must be positive", "k");
    declare_input("u", 1, blockflow::Feedthrough::kNone);
    declare_state_output("y", 0, 1);
    declare_sample_time(blockflow::SampleTime::continuous());
  }
  void configure(blockflow::Configuration& config) override {
    config.set_continuous_state_size(1);
    config.set_supplies_jacobian();
  }
  void initialize(blockflow::InitialContext& c) const override { c.continuous_state()[0] = x0_; }
  void output(blockflow::Context&) const override {}
  void derivatives(blockflow::Context& c) const override {
    c.derivatives()[0] = k_ * (c.input_value(0) - c.continuous_state()[0]);
  }
  bool jacobian(const blockflow::Context&, blockflow::BlockJacobian& j) const override {
    j.derivative_by_state(0, 0, -k_);
    j.derivative_by_input(0, 0, 0, k_);
    return true;
  }

 private:
  double k_, x0_;
};

void register_lag(blockflow::BlockRegistry& registry) {
  using K = blockflow::ParameterKind;
  registry.add({"PluginLag",
                "x' = k (u - x), y = x",
                {{"k", K::kScalar, "1", "rate [1/s]"}, {"x0", K::kScalar, "0", "x(0)"}},
                {{"u", "input"}},
                {{"y", "the state"}},
                [](const blockflow::ParameterValues& p) {
                  return std::make_unique<PluginLag>(p.scalar("k"), p.scalar("x0"));
                }});
}

}  // namespace

BLOCKFLOW_PLUGIN("lag", register_lag)
