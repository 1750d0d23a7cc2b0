// SUNDIALS' IDA as a blockflow solver: ida, for semi-explicit DAEs of index 1.
#pragma once

#include <memory>
#include <string_view>

#include "blockflow/solver.h"

namespace blockflow::detail {

// The IDA solver for n states, or nullptr for another name.
std::unique_ptr<Solver> make_ida(std::string_view name, int n, const SolverSettings& settings);

}  // namespace blockflow::detail
