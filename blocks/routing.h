// Signal routing; no state, no arithmetic.
//   Mux       y = [u1; u2; ...]: concatenates its inputs (inputs = N)
//   Demux     splits u into consecutive pieces: outputs = N equal ones, or widths = "2, 1"
//   Selector  y = u[indices], 1-based: indices = "3, 1"
//   Terminator  ends a signal: one input of any width, nothing computed
//   Ground      y = 0 (width = width): drives an input that has nothing to say
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

class Mux final : public Block {
 public:
  // <block type="Mux" name="X" inputs="3"/>
  explicit Mux(int inputs);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override { config.set_supplies_jacobian(); }
  void output(Context& c) const override;
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;
};

class Demux final : public Block {
 public:
  // <block type="Demux" name="parts" widths="2, 1"/>
  Demux(int outputs, std::vector<int> widths);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;

 private:
  std::vector<int> widths_;  // empty: equal pieces
};

class Selector final : public Block {
 public:
  // <block type="Selector" name="first" indices="1"/>
  explicit Selector(std::vector<int> indices);  // 0-based
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;

 private:
  std::vector<int> indices_;
};

class Terminator final : public Block {
 public:
  // <block type="Terminator" name="unused"/>
  Terminator();
  void configure(Configuration&) override {}  // any width
  void output(Context&) const override {}
};

class Ground final : public Block {
 public:
  // <block type="Ground" name="zero" width="3"/>
  explicit Ground(int width);
  void output(Context& c) const override { c.output(0).setZero(); }
};

void register_routing_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
