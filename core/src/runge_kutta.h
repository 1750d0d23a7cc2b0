// The solver families, each in its own file; solver.cpp picks one by name.
#pragma once

#include <memory>
#include <string_view>

#include "blockflow/solver.h"
#include "step_control.h"

namespace blockflow::detail {

std::unique_ptr<Solver> make_runge_kutta(std::string_view name, int n,
                                         const SolverSettings& settings);
std::unique_ptr<Solver> make_rosenbrock(std::string_view name, int n,
                                        const SolverSettings& settings);

}  // namespace blockflow::detail
