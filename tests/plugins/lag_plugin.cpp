// "PluginLag": a first-order lag, x' = k (u - x), y = x, with its partial derivatives: the same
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

// Two outputs of different feedthrough, x' = u - x: "now" = u (direct), "held" = x, which
// output() computes from the state and declares as depending on no input. Fed back, "held"
// closes no algebraic loop, "now" does (issue #20's test, through the plugin layer).
class Split final : public blockflow::Block {
 public:
  Split() {
    declare_input("u", 1);
    declare_output("now", 1);
    declare_output("held", 1, blockflow::DependsOn::nothing());
    declare_sample_time(blockflow::SampleTime::continuous());
  }
  void configure(blockflow::Configuration& config) override { config.set_continuous_state_size(1); }
  void output(blockflow::Context& c) const override {
    c.output_value(0) = c.input_value(0);
    c.output_value(1) = c.continuous_state()[0];
  }
  void derivatives(blockflow::Context& c) const override {
    c.derivatives()[0] = c.input_value(0) - c.continuous_state()[0];
  }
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
  registry.add({"PluginSplit",
                "now = u, held = x, x' = u - x",
                {},
                {{"u", "input"}},
                {{"now", "u"}, {"held", "the state, computed"}},
                [](const blockflow::ParameterValues&) { return std::make_unique<Split>(); }});
}

}  // namespace

BLOCKFLOW_PLUGIN("lag", register_lag)
