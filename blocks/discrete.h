// Discrete blocks: run at the hits of their sample time ("PERIOD" or "PERIOD, OFFSET").
//   UnitDelay      y(k) = x(k); x(k+1) = u(k); x(0) = initial   (no direct feedthrough)
//   ZeroOrderHold  y(k) = u(k), held until the next hit
#pragma once

#include "blockflow/registry.h"
#include "state_initial.h"

namespace blockflow::blocks {

class UnitDelay final : public Block {
 public:
  // <block type="UnitDelay" name="z" sample_time="1e-3" initial="0"/>
  UnitDelay(SampleTime sample_time, Eigen::VectorXd initial);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  // A scalar as a scalar: Eigen's copy of a run-time size costs some thirty instructions,
  // and a large model makes these calls at every hit.
  void output(Context& c) const override {
    if (c.output_width(0) == 1) {
      c.output_value(0) = c.discrete_state()[0];
    } else {
      c.output(0) = c.discrete_state();
    }
  }
  void update(Context& c) const override {
    if (c.input_width(0) == 1) {
      c.discrete_state()[0] = c.input_value(0);
    } else {
      c.discrete_state() = c.input(0);
    }
  }

 private:
  InitialState initial_;
};

class ZeroOrderHold final : public Block {
 public:
  // <block type="ZeroOrderHold" name="sampled" sample_time="Ts"/>
  explicit ZeroOrderHold(SampleTime sample_time);
  void output(Context& c) const override {
    if (c.output_width(0) == 1) {
      c.output_value(0) = c.input_value(0);  // as UnitDelay's
    } else {
      c.output(0) = c.input(0);
    }
  }
};

void register_discrete_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
