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
using OutputStates = std::vector<std::vector<std::vector<int>>>;
OutputStates output_state_dependence(const CompiledModel& model);

// A superset of the Jacobian's nonzeros: derivative i is in column j unless no path of
// direct feedthrough leads from state j to a block whose derivatives give x_i'. A block's
// derivatives are taken to read all its inputs and all its states, and an output it
// computes all its states; outputs of discrete and constant blocks do not change inside a
// step, and read none.
JacobianSparsity derivative_sparsity(const CompiledModel& model, const OutputStates& reads);
inline JacobianSparsity derivative_sparsity(const CompiledModel& model) {
  return derivative_sparsity(model, output_state_dependence(model));
}

// The columns in groups no two of which have a row in common (a greedy colouring, columns in
// order, each in the first group it fits): a difference quotient perturbs a group's states
// together, one evaluation per group.
std::vector<std::vector<int>> independent_columns(const JacobianSparsity& sparsity);

}  // namespace blockflow::detail
