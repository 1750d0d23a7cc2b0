#include "blockflow/block.h"

#include <algorithm>
#include <iterator>

#include "blockflow/detail/context_layout.h"
#include "blockflow/error.h"

namespace blockflow {

namespace {

void check_port(const char* what, std::size_t count, int width) {
  if (count >= static_cast<std::size_t>(kMaxPorts)) {
    throw BlockError(std::string("more than ") + std::to_string(kMaxPorts) + " " + what);
  }
  if (width != kInheritedWidth && (width < 0 || width > kMaxWidth)) {
    throw BlockError(std::string("a port width of ") + std::to_string(width) + " (" + what +
                     " are 0 to " + std::to_string(kMaxWidth) + " wide)");
  }
}

}  // namespace

namespace detail {

Placement place(std::vector<SignalSlice>& ports, std::span<const SignalSlice> inputs,
                std::span<const SignalSlice> outputs, const BlockStates& states) {
  ports.insert(ports.end(), inputs.rbegin(), inputs.rend());
  const std::size_t first_output = ports.size();
  ports.insert(ports.end(), outputs.begin(), outputs.end());
  std::size_t first_state = 0;  // the shared empty ones
  const SignalSlice own[] = {states.continuous, states.discrete, states.modes, states.scratch,
                             states.resource};
  static_assert(std::size(own) == kSharedStateSlices);
  if (std::any_of(std::begin(own), std::end(own), [](SignalSlice s) { return s.width > 0; })) {
    first_state = ports.size();
    ports.insert(ports.end(), std::begin(own), std::end(own));
  }
  return {first_output, static_cast<int>(first_state) - static_cast<int>(first_output)};
}

}  // namespace detail

int Block::declare_input(std::string name, int width, Feedthrough feedthrough) {
  check_port("inputs", declarations_->inputs.size(), width);
  declarations_->inputs.push_back({std::move(name), width, feedthrough});
  return static_cast<int>(declarations_->inputs.size()) - 1;
}

int Block::declare_output(std::string name, int width, DependsOn depends_on) {
  check_port("outputs", declarations_->outputs.size(), width);
  for (int input : depends_on.indices()) {
    if (input < 0 || input >= kMaxPorts) {
      throw BlockError("output '" + name + "' depends on input " + std::to_string(input) +
                       ", which cannot exist");
    }
  }
  declarations_->outputs.push_back(
      {std::move(name), width, Feedthrough::kDirect, kNotState, std::move(depends_on)});
  return static_cast<int>(declarations_->outputs.size()) - 1;
}

int Block::declare_state_output(std::string name, int first_state, int width) {
  if (first_state < 0) throw BlockError("a state output starts at a negative state element");
  const int port = declare_output(std::move(name), width, DependsOn::nothing());
  declarations_->outputs[port].state = first_state;
  return port;
}

int Block::declare_algebraic_output(std::string name, int residual, int width) {
  if (residual < 0 || residual >= kMaxPorts) {
    throw BlockError("algebraic output '" + name + "' drives input " + std::to_string(residual) +
                     " to zero, which cannot exist");
  }
  const int port = declare_output(std::move(name), width, DependsOn::inputs({residual}));
  declarations_->outputs[port].algebraic_residual = residual;
  return port;
}

void Block::infer_output_widths(std::span<const int> inputs, std::span<int> outputs) const {
  int widest = inputs.empty() ? 1 : kInheritedWidth;
  for (int w : inputs) widest = std::max(widest, w);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (declarations_->outputs[i].width == kInheritedWidth) outputs[i] = widest;
  }
}

void Block::configure(Configuration& config) {
  const int width = config.output_count() > 0 ? config.output_width(0) : 1;
  for (int i = 0; i < config.input_count(); ++i) {
    const int w = config.input_width(i);
    if (w != width && w != 1) {
      throw BlockError("input '" + inputs()[i].name + "' has width " + std::to_string(w) +
                       ", expected " + std::to_string(width) + " or 1");
    }
  }
}

}  // namespace blockflow
