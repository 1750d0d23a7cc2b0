#include "blockflow/solver.h"

#include <stdexcept>

#include "cvode_solver.h"
#include "ida_solver.h"
#include "runge_kutta.h"

namespace blockflow {

void Solver::interpolate(double, std::span<double>) const {
  throw std::logic_error(std::string(name()) + " has no dense output");
}

std::unique_ptr<Solver> make_solver(std::string_view name, int n, const SolverSettings& settings) {
  if (auto s = detail::make_runge_kutta(name, n, settings)) return s;
  if (auto s = detail::make_cvode(name, n, settings)) return s;
  if (auto s = detail::make_ida(name, n, settings)) return s;
  return detail::make_rosenbrock(name, n, settings);
}

std::vector<std::string> solver_names() {
  return {"euler", "heun", "rk4", "bs23", "dopri5", "rosenbrock23", "cvode", "cvode_adams", "ida"};
}

bool is_error_controlled(std::string_view name) {
  return name == "bs23" || name == "dopri5" || name == "rosenbrock23" || name == "cvode" ||
         name == "cvode_adams" || name == "ida";
}

bool integrates_algebraic_variables(std::string_view name) {
  return name == "ida";
}

}  // namespace blockflow
