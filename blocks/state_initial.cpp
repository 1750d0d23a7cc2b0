#include "state_initial.h"

#include "blockflow/error.h"

namespace blockflow::blocks {

InitialState::InitialState(Eigen::VectorXd initial) : initial_(std::move(initial)) {
  if (initial_.size() == 0) {
    throw BlockError("initial is empty; give one value, or one per element");
  }
}

int InitialState::check(const Configuration& config) const {
  const int w = config.output_width(0);
  if (config.input_width(0) != w) {
    throw BlockError("input 'u' has width " + std::to_string(config.input_width(0)) +
                     ", but output 'y' has width " + std::to_string(w));
  }
  if (initial_.size() != 1 && initial_.size() != w) {
    throw BlockError("initial has " + std::to_string(initial_.size()) +
                     " elements, but the signal has width " + std::to_string(w));
  }
  return w;
}

void InitialState::fill(Context::Vector state) const {
  if (initial_.size() == 1) {
    state.setConstant(initial_[0]);
  } else {
    state = initial_;
  }
}

}  // namespace blockflow::blocks
