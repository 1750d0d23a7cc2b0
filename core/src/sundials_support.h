// What the SUNDIALS solvers (cvode_solver.cpp, ida_solver.cpp) share: the engine's smallest
// step, when a step starts where the last ended, and how a failed step reads.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "blockflow/solver.h"

namespace blockflow::detail {

// The engine's smallest step, as for its own solvers: below it a state that blows up would
// have the solver creep on at one instant (x' = x^2 past its pole) instead of failing.
inline double sundials_minimum_step(double t) {
  return 16 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
}

// Whether t is where the last step ended, to a few ulps: the engine computes a step's end
// as t + h or as the hit it was cut at, which may differ from the solver's by rounding.
inline bool same_instant(double t, double last_end) {
  return std::abs(t - last_end) <= sundials_minimum_step(last_end);
}

// The state whose local error estimate `error`, weighted as the error test weighs it
// (`weights`), is the largest among the first n; else (no estimate: a failure before a step,
// or of the Newton iteration) the one of y largest against its tolerance, the one that blows
// up; -1 if none.
inline int worst_weighted(const double* error, const double* weights, const double* y, int n) {
  for (const double* measured : {error, y}) {
    int worst = -1;
    double largest = 0;
    for (int i = 0; i < n; ++i) {
      const double size = std::abs(measured[i] * weights[i]);
      if (size > largest) {
        largest = size;
        worst = i;
      }
    }
    if (worst >= 0) return worst;
  }
  return -1;
}

inline std::string number_17(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// "could not take a step from t = T: WHY (SOLVER's MESSAGE)".
inline std::string step_failure_text(double t, const std::string& why, const std::string& message) {
  std::string text = "could not take a step from t = " + number_17(t) + ": " + why;
  if (!message.empty()) text += " (" + message + ")";
  return text;
}

// Whether a step from t to `reached` stopped short of `limit` below the minimum step. A step
// of the minimum itself may end an ulp short of t + minimum: the solver's h may be an ulp
// below it, and t + h is rounded to t's ulps.
inline bool step_too_small(double t, double reached, double limit) {
  return reached < t + (1 - 1e-9) * sundials_minimum_step(t) && reached < limit;
}

[[noreturn]] inline void throw_step_too_small(double t, double reached, int worst_state) {
  throw SolverFailure("step size " + number_17(reached - t) + " is below the minimum " +
                          number_17(sundials_minimum_step(t)) + " at t = " + number_17(t),
                      worst_state);
}

}  // namespace blockflow::detail
