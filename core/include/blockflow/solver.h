// ODE solvers behind one interface. The simulator owns sample hits and major steps; a
// solver only advances the continuous state over one step it is allowed to take.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace blockflow {

// The continuous part of a model as the solver sees it: dx/dt = f(t, x).
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  // Writes f(t, x) into dx. `outputs_current` promises that the block outputs already in
  // the signal buffer were computed at exactly (t, x), so they need not be recomputed
  // (true for the first stage after a major step).
  virtual void derivatives(double t, const double* x, double* dx, bool outputs_current) = 0;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  // Advances x from t by at most h_max and returns the step taken. Fixed-step methods take
  // h_max itself (the simulator has already shortened it to land on the next hit);
  // error-controlled methods may take less.
  virtual double step(OdeSystem& system, double t, double h_max, std::span<double> x) = 0;
  // Derivative evaluations so far.
  long evaluations() const { return evaluations_; }

 protected:
  long evaluations_ = 0;
};

// A solver with workspace for `state_size` states, or nullptr for an unknown name.
std::unique_ptr<Solver> make_solver(std::string_view name, int state_size);
std::vector<std::string> solver_names();

}  // namespace blockflow
