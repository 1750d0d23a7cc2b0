// cvode and cvode_adams: SUNDIALS' CVODE behind the Solver interface (docs/solvers.md).
// BDF of variable order 1-5 with a Newton iteration, or Adams-Moulton of order 1-12 with a
// fixed-point iteration for non-stiff plants. BDF's Jacobian is CVODE's own difference
// quotients, one evaluation per state, where every derivative may read every state and no
// block gives its partials; else ours (solver_jacobian.h): the blocks' own partial
// derivatives where they give them, and one evaluation per group of the other states no
// derivative reads two of (from the diagram's sparsity, see jacobian_sparsity.h), into a
// dense LU or, for a large and sparse system, KLU's sparse LU. One call of step() is one CVODE step
// (CV_ONE_STEP), never past the engine's limit (CVodeSetStopTime); interpolate() is CVODE's dense
// output over that step (CVodeGetDky), from which the engine locates zero crossings and logs rows.
#include "cvode_solver.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "solver_jacobian.h"
#include "sundials_support.h"

namespace blockflow::detail {
namespace {

class CvodeSolver final : public SundialsSolver {
 public:
  CvodeSolver(bool stiff, int n, const SolverSettings& settings)
      : SundialsSolver(n), stiff_(stiff), n_(n), settings_(settings) {
    y_ = N_VNew_Serial(n, context_);
    memory_ = CVodeCreate(stiff ? CV_BDF : CV_ADAMS, context_);
    if (y_ == nullptr || memory_ == nullptr) {
      release();
      throw std::bad_alloc();
    }
    CVodeSetErrHandlerFn(memory_, &SundialsSolver::keep_message,
                         static_cast<SundialsSolver*>(this));
  }
  ~CvodeSolver() override { release(); }

  std::string_view name() const override { return stiff_ ? "cvode" : "cvode_adams"; }

  double step(OdeSystem& system, double t, double h_max, std::span<double> x) override {
    system_ = &system;
    double* y = N_VGetArrayPointer(y_);
    // A state the last step did not leave starts CVODE afresh: order 1, its history dropped.
    if (needs_start(t, x, y)) {
      std::copy(x.begin(), x.end(), y);
      start(t);
    }
    check(CVodeSetStopTime(memory_, t + h_max), "CVodeSetStopTime");
    check(CVodeSetMinStep(memory_, sundials_minimum_step(t)), "CVodeSetMinStep");
    double reached = t;
    clear_message();
    const int flag = CVode(memory_, t + h_max, y_, &reached, CV_ONE_STEP);
    const double h = finish_step(flag, t, h_max, reached, y, x);
    count();
    return h;
  }

 private:
  int dense_output(double t, N_Vector v) const override { return CVodeGetDky(memory_, t, 0, v); }

  static int right_hand_side(double t, N_Vector y, N_Vector dy, void* self) {
    auto* solver = static_cast<CvodeSolver*>(self);
    if (solver->block_failed()) return -1;
    try {
      solver->system_->derivatives(t, N_VGetArrayPointer(y), N_VGetArrayPointer(dy), false);
      return 0;
    } catch (...) {
      return solver->keep_block_failure();  // thrown again once CVode() returns
    }
  }

  void start(double t) {
    if (!initialized_) {
      check(CVodeInit(memory_, &CvodeSolver::right_hand_side, t, y_), "CVodeInit");
      check(CVodeSetUserData(memory_, this), "CVodeSetUserData");
      configure();
      initialized_ = true;
    } else {
      check(CVodeReInit(memory_, t, y_), "CVodeReInit");
    }
    started(t, n_);
  }

  void configure() {
    const std::vector<double>& atol = settings_.atol;
    if (atol.size() == 1) {
      check(CVodeSStolerances(memory_, settings_.rtol, atol.front()), "CVodeSStolerances");
    } else {
      absolute_ = N_VNew_Serial(n_, context_);
      std::copy(atol.begin(), atol.end(), N_VGetArrayPointer(absolute_));
      check(CVodeSVtolerances(memory_, settings_.rtol, absolute_), "CVodeSVtolerances");
    }
    if (stiff_) {
      configure_linear_solver();
    } else {
      nonlinear_ = SUNNonlinSol_FixedPoint(y_, 0, context_);
      check(CVodeSetNonlinearSolver(memory_, nonlinear_), "CVodeSetNonlinearSolver");
    }
    if (std::isfinite(settings_.max_step)) {
      check(CVodeSetMaxStep(memory_, settings_.max_step), "CVodeSetMaxStep");
    }
    if (settings_.initial_step > 0) {
      check(CVodeSetInitStep(memory_, settings_.initial_step), "CVodeSetInitStep");
    }
    if (settings_.max_order > 0) {
      const int highest = stiff_ ? 5 : 12;
      check(CVodeSetMaxOrd(memory_, std::min(settings_.max_order, highest)), "CVodeSetMaxOrd");
    }
    check(CVodeSetMaxErrTestFails(memory_, settings_.max_rejections), "CVodeSetMaxErrTestFails");
  }

  // The Newton iteration's linear solver, and our Jacobian where it saves evaluations.
  void configure_linear_solver() {
    jacobian_.emplace(*system_);
    if (!jacobian_->saves_evaluations()) jacobian_.reset();
    const long nonzeros = jacobian_ ? static_cast<long>(jacobian_->sparsity().rows.size()) : 0;
    const LinearAlgebra made = make_linear_algebra(y_, n_, nonzeros, context_);
    matrix_ = made.matrix;
    linear_ = made.solver;
    sparse_ = made.sparse;
    check(CVodeSetLinearSolver(memory_, linear_, matrix_), "CVodeSetLinearSolver");
    if (jacobian_) {
      values_.resize(jacobian_->sparsity().rows.size());
      check(CVodeSetJacFn(memory_, &CvodeSolver::jacobian), "CVodeSetJacFn");
    }
  }

  static int jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector tmp1,
                      N_Vector tmp2, N_Vector tmp3) {
    auto* solver = static_cast<CvodeSolver*>(self);
    if (solver->block_failed()) return -1;
    try {
      return solver->form_jacobian(t, y, fy, J, tmp1, tmp2, tmp3);
    } catch (...) {
      return solver->keep_block_failure();  // thrown again once CVode() returns
    }
  }

  // df/dx (solver_jacobian.h), its difference quotients with CVODE's own increments
  // (cvLsDenseDQJac): sqrt(unit roundoff) relative to |x_j|, at least a size the error
  // weights and the step make significant.
  int form_jacobian(double t, N_Vector y_vector, N_Vector f_vector, SUNMatrix J, N_Vector weights,
                    N_Vector perturbed_vector, N_Vector f_perturbed) {
    if (CVodeGetErrWeights(memory_, weights) != CV_SUCCESS) return -1;
    double h = 0;
    CVodeGetCurrentStep(memory_, &h);
    const double roundoff = std::numeric_limits<double>::epsilon();
    const double f_norm = N_VWrmsNorm(f_vector, weights);
    const double smallest = f_norm != 0 ? 1000 * std::abs(h) * roundoff * n_ * f_norm : 1;
    const double* y = N_VGetArrayPointer(y_vector);
    const double* f = N_VGetArrayPointer(f_vector);
    const double* w = N_VGetArrayPointer(weights);
    auto increment = [&](int j) {
      return std::max(std::sqrt(roundoff) * std::abs(y[j]), smallest / w[j]);
    };
    auto evaluate = [&](double*, double*) {
      return right_hand_side(t, perturbed_vector, f_perturbed, this) == 0;
    };
    const SolverJacobian::Outcome outcome =
        jacobian_->compute(t, y, f, N_VGetArrayPointer(perturbed_vector),
                           N_VGetArrayPointer(f_perturbed), increment, evaluate, values_.data());
    stats_.evaluations += outcome.evaluations;
    if (!outcome.formed) return -1;
    fill_matrix(J, sparse_, jacobian_->sparsity(), values_.data());
    return 0;
  }

  // The state whose local error estimate, weighted as the test weighs it, is the largest.
  // Else (no estimate: a failure before a step, or of the Newton iteration) the state
  // largest against its tolerance, the one that blows up.
  int worst_state() const override {
    return worst_state_of(memory_, y_, CVodeGetEstLocalErrors, CVodeGetErrWeights);
  }

  std::string why(int flag) const override {
    switch (flag) {
      case CV_TOO_MUCH_WORK:
        return "too many steps";
      case CV_TOO_MUCH_ACC:
        return "rtol and atol ask for more accuracy than the arithmetic has";
      case CV_ERR_FAILURE:
        return "the error test failed repeatedly (or with the step at its minimum)";
      case CV_CONV_FAILURE:
        return "the Newton iteration failed to converge repeatedly (a stiff plant with a "
               "discontinuity, or a step at its minimum)";
      case CV_ILL_INPUT:
        return "a setting CVODE cannot take (an atol of 0 on a state that starts at 0?)";
      case CV_LSETUP_FAIL:
      case CV_LSOLVE_FAIL:
        return "the linear solver failed (a singular Jacobian)";
      default:
        return "CVODE error " + std::to_string(flag);
    }
  }

  void count() {
    long steps = 0, evaluations = 0, jacobian_evaluations = 0, jacobians = 0, setups = 0,
         error_fails = 0, convergence_fails = 0;
    CVodeGetNumSteps(memory_, &steps);
    CVodeGetNumRhsEvals(memory_, &evaluations);
    CVodeGetNumErrTestFails(memory_, &error_fails);
    CVodeGetNumNonlinSolvConvFails(memory_, &convergence_fails);
    if (stiff_) {
      CVodeGetNumLinRhsEvals(memory_, &jacobian_evaluations);
      CVodeGetNumJacEvals(memory_, &jacobians);
      CVodeGetNumLinSolvSetups(memory_, &setups);
    }
    add_counts({steps, error_fails + convergence_fails, evaluations + jacobian_evaluations,
                jacobians, setups});
  }

  static void check(int flag, const char* call) {
    if (flag < 0) throw SolverFailure(std::string("cvode: ") + call + " failed", -1);
  }

  void release() {
    if (memory_ != nullptr) CVodeFree(&memory_);
    if (linear_ != nullptr) SUNLinSolFree(linear_);
    if (nonlinear_ != nullptr) SUNNonlinSolFree(nonlinear_);
    if (matrix_ != nullptr) SUNMatDestroy(matrix_);
    for (N_Vector v : {y_, absolute_}) {
      if (v != nullptr) N_VDestroy(v);
    }
  }

  bool stiff_;
  int n_;
  SolverSettings settings_;
  void* memory_ = nullptr;
  N_Vector y_ = nullptr, absolute_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_ = nullptr;
  SUNNonlinearSolver nonlinear_ = nullptr;
  OdeSystem* system_ = nullptr;
  // BDF's Jacobian, where ours saves evaluations, into a sparse matrix or not.
  std::optional<SolverJacobian> jacobian_;
  std::vector<double> values_;  // in the sparsity's order
  bool sparse_ = false;
  bool initialized_ = false;
};

}  // namespace

std::unique_ptr<Solver> make_cvode(std::string_view name, int n, const SolverSettings& settings) {
  if (name != "cvode" && name != "cvode_adams") return nullptr;
  return std::make_unique<CvodeSolver>(name == "cvode", std::max(n, 1), settings);
}

}  // namespace blockflow::detail
