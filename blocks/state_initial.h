// What the Integrator and the UnitDelay share: a state as wide as the signal through them,
// started from `initial` (one value for every element, or one per element).
#pragma once

#include "blockflow/block.h"

namespace blockflow::blocks {

class InitialState {
 public:
  // Throws BlockError for an empty `initial`.
  explicit InitialState(Eigen::VectorXd initial);

  // A vector initial value fixes the width, which lets such a block start a feedback loop.
  int width_or(int input_width) const {
    return initial_.size() > 1 ? static_cast<int>(initial_.size()) : input_width;
  }
  // Checks the widths (BlockError) and returns the state's size.
  int check(const Configuration& config) const;
  void fill(Context::Vector state) const;
  // Element i's initial value.
  double value(int i) const { return initial_[initial_.size() == 1 ? 0 : i]; }

 private:
  Eigen::VectorXd initial_;
};

}  // namespace blockflow::blocks
