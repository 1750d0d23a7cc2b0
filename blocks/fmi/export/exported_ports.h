// An exported FMU's inputs and outputs inside its diagram: each top-level inport becomes a
// source that shows the input's value as the master last set it, each outport a sink that
// keeps its signal's value at major steps for the master to get. Their values live outside
// the model (the instance's), so that a master reads and writes them without a run's help.
#pragma once

#include "blockflow/block.h"

namespace blockflow::fmi {

class ExportedInput final : public Block {
 public:
  explicit ExportedInput(const double* value) : value_(value) {
    declare_output("y", 1);
    // Piecewise constant, but changed only from outside: the master's changes are events
    // (Simulation::refresh_outputs), seen at every evaluation in between.
    declare_sample_time(SampleTime::continuous());
  }
  void output(Context& c) const override { c.output_value(0) = *value_; }

 private:
  const double* value_;
};

class ExportedOutput final : public Block {
 public:
  explicit ExportedOutput(double* value) : value_(value) {
    declare_input("u", 1);
    declare_sample_time(SampleTime::continuous());
  }
  void output(Context& c) const override {
    if (c.major_step()) *value_ = c.input_value(0);
  }

 private:
  double* value_;
};

}  // namespace blockflow::fmi
