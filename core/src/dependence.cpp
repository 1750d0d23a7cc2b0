#include "dependence.h"

#include <algorithm>

namespace blockflow::detail {

std::vector<int> inputs_of_output(const Block& block, std::size_t output) {
  const auto& inputs = block.inputs();
  const PortDeclaration& out = block.outputs()[output];
  std::vector<int> on;
  if (out.state != kNotState) return on;
  if (out.depends_on.on_direct_inputs()) {
    for (std::size_t p = 0; p < inputs.size(); ++p) {
      if (inputs[p].feedthrough == Feedthrough::kDirect) on.push_back(static_cast<int>(p));
    }
  }
  for (int p : out.depends_on.indices()) {
    if (p >= 0 && p < static_cast<int>(inputs.size())) on.push_back(p);
  }
  std::sort(on.begin(), on.end());
  on.erase(std::unique(on.begin(), on.end()), on.end());
  return on;
}

std::vector<char> inputs_read_by_outputs(const Block& block) {
  const auto& inputs = block.inputs();
  std::vector<char> reads(inputs.size(), 0);
  for (std::size_t o = 0; o < block.outputs().size(); ++o) {
    for (int p : inputs_of_output(block, o)) reads[static_cast<std::size_t>(p)] = 1;
  }
  if (block.outputs().empty()) {
    for (std::size_t p = 0; p < inputs.size(); ++p) {
      reads[p] = inputs[p].feedthrough == Feedthrough::kDirect;
    }
  }
  return reads;
}

}  // namespace blockflow::detail
