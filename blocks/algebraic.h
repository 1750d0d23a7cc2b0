// Algebraic constraints (docs/blocks.md; the engine's side: Block::declare_algebraic_output).
//   AlgebraicConstraint  z such that f(z) = 0: its input f, computed from z through direct
//                        feedthrough, is driven to zero by Newton's method at every
//                        evaluation, or integrated as a DAE's algebraic variable by ida
//                        (Simulink's Algebraic Constraint)
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

class AlgebraicConstraint final : public Block {
 public:
  // <block type="AlgebraicConstraint" name="z" initial_guess="1"/>
  explicit AlgebraicConstraint(Eigen::VectorXd initial_guess);
  void configure(Configuration& config) override;
  // The first guess; after it, each solve starts from the last one's z.
  void initialize(InitialContext& c) const override;
  // z is the engine's to choose: nothing to compute.
  void output(Context&) const override {}
  static BlockType type();

 private:
  Eigen::VectorXd initial_guess_;
};

void register_algebraic_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
