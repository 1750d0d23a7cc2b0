// Continuous blocks: states integrated by the solver between major steps.
//   Integrator  dx/dt = u, y = x, x(0) = initial   (no direct feedthrough); with limits or
//               a reset, IntegratorWithEvents
//   Derivative  y(t) = (u(t) - u(t_k)) / (t - t_k), t_k the last major step (Simulink's):
//               at a major step the difference quotient of the last two; 0 at the first
#pragma once

#include "blockflow/registry.h"
#include "discrete.h"  // Limits
#include "events.h"    // ResetEdge
#include "state_initial.h"

namespace blockflow::blocks {

class Integrator final : public Block {
 public:
  // <block type="Integrator" name="x" initial="0"/>
  // state_port: a second output `state`, the same x (see IntegratorWithEvents).
  explicit Integrator(Eigen::VectorXd initial, bool state_port = false);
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
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;

 private:
  void general_derivatives(Context& c) const;
  InitialState initial_;
  bool scalar_ = false;  // one state: set by configure()
};

// The Integrator with Simulink's options: a state held between `lower` and `upper` (it stops
// at a limit and leaves it when the input turns back) and a reset on the edges of input
// `reset` (or, level, where it becomes non-zero, held while it stays so) to `initial` or to
// input `x0`. Each switch is an event: located by a zero crossing, applied by reset() at the
// major step just past it.
//
// Modes, per state element: the limit it is held at (-1, 0, +1); then, per element of the
// reset signal, what it was at the last major step (0 before the first; else 2 + its sign).
class IntegratorWithEvents final : public Block {
 public:
  // <block type="Integrator" name="v" reset="falling" initial_source="external"
  //        state_port="on"/>
  struct Ports {
    bool saturation = false;  // -1/0/+1: the limit held at
    bool state = false;       // x again, as Simulink's state port
  };
  IntegratorWithEvents(Eigen::VectorXd initial, Limits limits, ResetEdge edge,
                       bool external_initial, Ports ports);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  // The saturation output: the limit each element is held at (as reset() decided it).
  void output(Context& c) const override;
  void derivatives(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;
  // At every major step: the resets due, then the limits held (the state put on one).
  bool reset(ResetContext& c) const override;

 private:
  InitialState initial_;
  Limits limits_;
  ResetEdge edge_;
  bool has_saturation_port_;
  int reset_port_ = -1, x0_port_ = -1;
  int width_ = 0, reset_width_ = 0;  // set by configure()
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
