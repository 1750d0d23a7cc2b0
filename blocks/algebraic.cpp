#include "algebraic.h"

#include <string>
#include <utility>

namespace blockflow::blocks {

AlgebraicConstraint::AlgebraicConstraint(Eigen::VectorXd initial_guess)
    : initial_guess_(std::move(initial_guess)) {
  const int f = declare_input("f");
  declare_algebraic_output("z", f);
}

void AlgebraicConstraint::configure(Configuration& config) {
  const int width = config.output_width(0);
  if (initial_guess_.size() != 1 && initial_guess_.size() != width) {
    throw BlockError("initial_guess has " + std::to_string(initial_guess_.size()) +
                     " values; z has " + std::to_string(width) +
                     " elements (give one, or one each)");
  }
}

void AlgebraicConstraint::initialize(InitialContext& c) const {
  auto z = c.output(0);
  if (initial_guess_.size() == 1) {
    z.setConstant(initial_guess_[0]);
  } else {
    z = initial_guess_;
  }
}

BlockType AlgebraicConstraint::type() {
  return {"AlgebraicConstraint",
          "z such that f(z) = 0 (Simulink's Algebraic Constraint): wire f, computed from z "
          "through direct feedthrough, back to the input; the engine drives it to zero by "
          "Newton's method at every evaluation (under ida, z is the DAE's algebraic variable), "
          "to algebraic_tolerance x max(1, |z|): scale a z much smaller than 1",
          {{"initial_guess", ParameterKind::kVector, "0",
            "z's first guess: one value, or one per element (later solves start from the last)"}},
          {{"f", "the constraint's value, any width; driven to zero"}},
          {{"z", "as wide as f: the value that makes f zero"}},
          [](const ParameterValues& p) {
            return std::make_unique<AlgebraicConstraint>(p.vector("initial_guess"));
          }};
}

void register_algebraic_blocks(BlockRegistry& registry) {
  registry.add(AlgebraicConstraint::type());
}

}  // namespace blockflow::blocks
