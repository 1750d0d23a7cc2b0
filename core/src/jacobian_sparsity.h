// Which state derivatives can change with which states, from a compiled model's connections
// and its blocks' direct feedthrough: the Jacobian's sparsity, and the groups of columns a
// finite-difference Jacobian can perturb at once (docs/solvers.md, cvode).
#pragma once

#include <vector>

#include "blockflow/model.h"
#include "blockflow/solver.h"

namespace blockflow::detail {

// Per block, per output port: the states (sorted, each once) its value may change with
// inside a step, through direct feedthrough. An output a block computes reads all its
// states; outputs of discrete and constant blocks do not change inside a step, and read none.
// With `algebraic_variables`, as a DAE solver evaluates the model (DaeSystem::residuals):
// the cut outputs of the loops with algebraic variables (AlgebraicLoop::algebraic_offset)
// are variables of their own, numbered after the states (continuous_state_size + their
// index among the algebraic variables), which the outputs they reach read instead of what
// the loop solves them from.
using OutputStates = std::vector<std::vector<std::vector<int>>>;
OutputStates output_state_dependence(const CompiledModel& model, bool algebraic_variables = false);

// A superset of the Jacobian's nonzeros: derivative i is in column j unless no path of
// direct feedthrough leads from state j to a block whose derivatives give x_i'. A block's
// derivatives are taken to read all its inputs and all its states, and an output it
// computes all its states; outputs of discrete and constant blocks do not change inside a
// step, and read none.
JacobianSparsity derivative_sparsity(const CompiledModel& model, const OutputStates& reads);
inline JacobianSparsity derivative_sparsity(const CompiledModel& model) {
  return derivative_sparsity(model, output_state_dependence(model));
}

// Where dF/dy + c dF/dy' may be nonzero for the DAE F(t, y, y') = 0 a DAE solver
// integrates, y = (x, z) (ida): F = x' - f(t, x, z) in the states' rows (their diagonal
// always), g(t, x, z) in the algebraic variables': the input a constraint drives to zero, or
// a loop's cut output computed around the loop less its guess.
JacobianSparsity residual_sparsity(const CompiledModel& model);

// Every entry of a size x size Jacobian: the pattern of a system that gives none.
JacobianSparsity dense_sparsity(int size);

// The columns in groups no two of which have a row in common (a greedy colouring, columns in
// order, each in the first group it fits): a difference quotient perturbs a group's states
// together, one evaluation per group.
std::vector<std::vector<int>> independent_columns(const JacobianSparsity& sparsity);

}  // namespace blockflow::detail
