// Signal routing.
//   Mux  y = [u1; u2; ...]: concatenates its inputs (inputs = N)
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

class Mux final : public Block {
 public:
  // <block type="Mux" name="X" inputs="3"/>
  explicit Mux(int inputs);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration&) override {}
  void output(Context& c) const override;
};

void register_routing_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
