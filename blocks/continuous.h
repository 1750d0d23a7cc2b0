// Continuous blocks: states integrated by the solver between major steps.
//   Integrator  dx/dt = u, y = x, x(0) = initial   (no direct feedthrough)
//   Derivative  y(t) = (u(t) - u(t_k)) / (t - t_k), t_k the last major step (Simulink's):
//               at a major step the difference quotient of the last two; 0 at the first
#pragma once

#include "blockflow/registry.h"
#include "state_initial.h"

namespace blockflow::blocks {

class Integrator final : public Block {
 public:
  // <block type="Integrator" name="x" initial="0"/>
  explicit Integrator(Eigen::VectorXd initial);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  // y is the state itself (a state output): the engine never calls this.
  void output(Context&) const override {}
  void derivatives(Context& c) const override {
    if (scalar_) {
      c.derivatives()[0] = c.input_value(0);
    } else {
      general_derivatives(c);
    }
  }

 private:
  void general_derivatives(Context& c) const;
  InitialState initial_;
  bool scalar_ = false;  // one state: set by configure()
};

// What it keeps of the last major step, in its discrete state (updated after every major
// step): [taken, t_k, u(t_k)..., y(t_k)...]; y(t_k) is given again at t_k.
class Derivative final : public Block {
 public:
  // <block type="Derivative" name="du"/>
  Derivative();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  static BlockType type();
};

void register_continuous_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
