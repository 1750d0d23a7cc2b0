// ODE solvers behind one interface. The simulator owns sample hits, zero crossings and
// major steps; a solver only advances the continuous state over one step it may take.
//
// Fixed-step methods (euler, heun, rk4) take exactly the step they are offered.
// Error-controlled methods (dopri5, bs23, rosenbrock23) take at most that step, retrying
// with smaller ones until the error estimate is within rtol/atol, keep their own proposal
// for the next step, and can interpolate the state inside the step they just took.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

// States [begin, end) of a system's state vector.
struct StateRange {
  int begin;
  int end;
};

class OdeSystemParts;
class DaeSystem;

// Where the Jacobian df/dx of a system may be nonzero, by column: the derivatives x_i' that
// may change with state j are rows[column_starts[j]] ... rows[column_starts[j + 1] - 1],
// sorted; every other entry of column j is zero.
struct JacobianSparsity {
  int size = 0;
  std::vector<int> column_starts;  // size + 1
  std::vector<int> rows;
};

// The continuous part of a model as the solver sees it: dx/dt = f(t, x).
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  // Writes f(t, x) into dx. `outputs_current` promises that the block outputs already in
  // the signal buffer were computed at exactly (t, x), so they need not be recomputed
  // (true for the first stage after a major step).
  virtual void derivatives(double t, const double* x, double* dx, bool outputs_current) = 0;
  // Where a solver may build the state of a stage it is about to evaluate (size() values,
  // overwritten by the system's next evaluation), or nullptr: the system would otherwise
  // copy the stage there (the engine's signal buffer, which state outputs are read from).
  // A fixed-step method also leaves there the state its step reached (see
  // Solver::leaves_state_in_stage).
  virtual double* stage_state() { return nullptr; }

  // Where df/dx may be nonzero, or nullptr: anywhere. Computed at the first call, kept
  // for the system's life.
  virtual const JacobianSparsity* jacobian_sparsity() { return nullptr; }
  // The columns of df/dx that jacobian() gives, sorted: those of the states from which every
  // path to a derivative passes only blocks that give their own partial derivatives
  // (Block::jacobian). None by default. Computed at the first call, kept for the system's life.
  virtual std::span<const int> analytic_columns() { return {}; }
  // Evaluates the system at (t, x), then writes analytic_columns() of df/dx there into
  // `values`, in jacobian_sparsity()'s order (its other entries untouched). False where a
  // block could not give its partials: the solver then differentiates every column.
  virtual bool jacobian(double /*t*/, const double* /*x*/, double* /*values*/) { return false; }
  // For a DAE solver, which integrates y = (x, z) (z: DaeSystem's algebraic variables, none
  // for an ODE): where dF/dy + c dF/dy' of F = (x' - f, g) may be nonzero, or nullptr:
  // anywhere. Computed at the first call, kept for the system's life.
  virtual const JacobianSparsity* residual_sparsity() { return nullptr; }

  // The system in parts (see OdeSystemParts), or nullptr: whole. Not virtual: a solver
  // that can use parts asks at every step.
  OdeSystemParts* parts() const { return parts_; }
  // The system as a DAE (see DaeSystem), or nullptr: an ODE.
  DaeSystem* dae() const { return dae_; }

 protected:
  void set_parts(OdeSystemParts* parts) { parts_ = parts; }
  void set_dae(DaeSystem* dae) { dae_ = dae; }

 private:
  OdeSystemParts* parts_ = nullptr;
  DaeSystem* dae_ = nullptr;
};

// Optional, beside an OdeSystem whose evaluations solve algebraic variables z (the elements
// of its algebraic outputs, see Block::declare_algebraic_output) for each state: the system
// as the semi-explicit DAE it is, x' = f(t, x, z), 0 = g(t, x, z), for a DAE solver (ida)
// to integrate z with x instead of solving it at every evaluation.
class DaeSystem {
 public:
  virtual ~DaeSystem() = default;
  virtual int algebraic_size() const = 0;
  // z as the system's last evaluation left it: solved, at the state it was made at.
  virtual void algebraic_values(double* z) const = 0;
  // f and g at (t, x, z), z taken as given, not solved (the model's other algebraic loops
  // still are).
  virtual void residuals(double t, const double* x, const double* z, double* dx, double* g) = 0;
};

// Optional, beside an OdeSystem: a large system may come in parts, which a fixed-step
// explicit method integrates one after the other: every stage of the step over part 0,
// then over part 1, and so on, so that a part's blocks stay in the cache for the whole step,
// not for one stage. A system makes parts only where this gives the numbers of the whole,
// bit for bit: a part's stages read only its own states and what earlier parts computed at
// the same stage. A method whose stages need the whole state at once (an error estimate, a
// Jacobian) calls OdeSystem::derivatives() and ignores parts; so may any method.
class OdeSystemParts {
 public:
  virtual ~OdeSystemParts() = default;
  virtual int count() const = 0;  // at least 2
  // Part p's states (the parts' ranges cover the state once).
  virtual std::span<const StateRange> states(int p) const = 0;
  // As OdeSystem::derivatives(), at stage `stage` (0, 1, ... in the order the method takes
  // them) of a step, for part p's states only.
  virtual void derivatives(int p, int stage, double t, const double* x, double* dx,
                           bool outputs_current) = 0;
};

struct SolverSettings {
  double rtol = 1e-6;
  std::vector<double> atol{1e-9};  // one value, or one per state
  double max_step = std::numeric_limits<double>::infinity();
  double initial_step = 0;  // 0: chosen from the derivatives at the start
  int max_rejections = 64;  // in a row, before the run fails
  int max_order = 0;        // cvode, ida, cvode_adams: the highest order (0: 5, 5, 12)
};

struct SolverStats {
  long accepted = 0;
  long rejected = 0;
  long evaluations = 0;  // of f(t, x)
  long jacobians = 0;
  long factorizations = 0;
};

// Why an error-controlled step could not be taken.
class SolverFailure : public std::exception {
 public:
  SolverFailure(std::string message, int worst_state)
      : message_(std::move(message)), worst_state_(worst_state) {}
  const char* what() const noexcept override { return message_.c_str(); }
  // The state with the largest error estimate, or -1.
  int worst_state() const { return worst_state_; }

 private:
  std::string message_;
  int worst_state_;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string_view name() const = 0;
  virtual bool error_controlled() const { return false; }
  // Whether step() leaves the state it returns in the system's stage_state() too (when the
  // system has one), as the fixed-step methods do: the system's next outputs then read it
  // there without a copy, which would load the state just stored, on the step's critical
  // path (and, copied a vector at a time, from stores a double at a time: a stall).
  virtual bool leaves_state_in_stage() const { return false; }

  // Advances x from t by at most h_max and returns the step taken. Throws SolverFailure.
  virtual double step(OdeSystem& system, double t, double h_max, std::span<double> x) = 0;

  // Error-controlled methods: the state at t0 + theta·h within the last step (t0, h), 0 <=
  // theta <= 1, written to `out`.
  virtual void interpolate(double theta, std::span<double> out) const;

  // After an event set the state anew: the next step starts as the first did, from a step
  // chosen for the state as it now is (no proposal or error history from before the event).
  virtual void restart() {}

  const SolverStats& stats() const { return stats_; }

 protected:
  SolverStats stats_;
};

// A solver with workspace for `state_size` states, or nullptr for an unknown name.
std::unique_ptr<Solver> make_solver(std::string_view name, int state_size,
                                    const SolverSettings& settings = {});
std::vector<std::string> solver_names();
bool is_error_controlled(std::string_view name);
// Whether the solver integrates a model's algebraic variables itself (see DaeSystem): ida.
bool integrates_algebraic_variables(std::string_view name);

}  // namespace blockflow

BLOCKFLOW_API_END
