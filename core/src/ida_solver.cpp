// ida: SUNDIALS' IDA behind the Solver interface (docs/solvers.md). Variable-order BDF (1-5)
// on F(t, y, y') = 0 with y = (x, z): the continuous states x, with F = x' - f(t, x, z), and
// the model's algebraic variables z (its blocks' algebraic outputs, DaeSystem), with
// F = g(t, x, z), the inputs they drive to zero. IDA integrates z with x instead of the engine
// solving z at every evaluation; a model without algebraic variables is an ODE to it.
// Consistent initial values by IDACalcIC (z and x' from x). As cvode does, one call of
// step() is one IDA step (IDA_ONE_STEP), never past the engine's limit (IDASetStopTime),
// and interpolate() is IDA's dense output (IDAGetDky), of x. The Jacobian is formed by
// difference quotients, a group of the unknowns per evaluation where the diagram's
// sparsity allows (jacobian_sparsity.h, residual_sparsity), into a dense LU or, for a large
// and sparse system, KLU's.
#include "ida_solver.h"

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "jacobian_sparsity.h"
#include "sundials_support.h"

namespace blockflow::detail {
namespace {

class IdaSolver final : public SundialsSolver {
 public:
  IdaSolver(int n, const SolverSettings& settings) : SundialsSolver(n), n_(n), settings_(settings) {
    memory_ = IDACreate(context_);
    if (memory_ == nullptr) throw std::bad_alloc();
    IDASetErrHandlerFn(memory_, &SundialsSolver::keep_message, static_cast<SundialsSolver*>(this));
  }
  ~IdaSolver() override { release(); }

  std::string_view name() const override { return "ida"; }

  double step(OdeSystem& system, double t, double h_max, std::span<double> x) override {
    system_ = &system;
    if (y_ == nullptr) allocate(system);
    double* y = N_VGetArrayPointer(y_);
    // As cvode: a state the last step did not leave starts IDA afresh from it, with z and
    // x' made consistent with it.
    if (needs_start(t, x, y)) {
      std::copy(x.begin(), x.end(), y);
      start(t, h_max);
    }
    check(IDASetStopTime(memory_, t + h_max), "IDASetStopTime");
    check(IDASetMinStep(memory_, sundials_minimum_step(t)), "IDASetMinStep");
    double reached = t;
    clear_message();
    const int flag = IDASolve(memory_, t + h_max, &reached, y_, yp_, IDA_ONE_STEP);
    const double h = finish_step(flag, t, h_max, reached, y, x);
    count();
    return h;
  }

 private:
  int dense_output(double t, N_Vector v) const override { return IDAGetDky(memory_, t, 0, v); }
  // F(t, y, y') into r: x' - f and g (the engine evaluates the diagram at x and z).
  static int residual(double t, N_Vector y, N_Vector yp, N_Vector r, void* self) {
    auto* solver = static_cast<IdaSolver*>(self);
    if (solver->block_failed()) return -1;
    try {
      solver->evaluate(t, N_VGetArrayPointer(y), N_VGetArrayPointer(r));
      const double* p = N_VGetArrayPointer(yp);
      double* out = N_VGetArrayPointer(r);
      for (int i = 0; i < solver->n_; ++i) out[i] = p[i] - out[i];
      return 0;
    } catch (...) {
      return solver->keep_block_failure();  // thrown again once IDASolve() returns
    }
  }

  // f(t, x, z) into out[0, n), g into out[n, n + m).
  void evaluate(double t, const double* y, double* out) {
    if (m_ == 0) {
      system_->derivatives(t, y, out, false);
    } else {
      system_->dae()->residuals(t, y, y + n_, out, out + n_);
    }
  }

  void allocate(OdeSystem& system) {
    m_ = system.dae() == nullptr ? 0 : system.dae()->algebraic_size();
    const int size = n_ + m_;
    y_ = N_VNew_Serial(size, context_);
    yp_ = N_VNew_Serial(size, context_);
    if (y_ == nullptr || yp_ == nullptr) throw std::bad_alloc();
  }

  // y = (x, z) with z as the engine last solved it, y' = (f, 0); then IDACalcIC makes z and
  // x' consistent with x, over a first step of at most h_max.
  void start(double t, double h_max) {
    double* y = N_VGetArrayPointer(y_);
    double* yp = N_VGetArrayPointer(yp_);
    if (m_ > 0) system_->dae()->algebraic_values(y + n_);
    std::vector<double> f(static_cast<std::size_t>(n_ + m_));
    evaluate(t, y, f.data());
    rethrow_block_failure();
    std::copy(f.begin(), f.begin() + n_, yp);
    std::fill(yp + n_, yp + n_ + m_, 0.0);
    if (!initialized_) {
      check(IDAInit(memory_, &IdaSolver::residual, t, y_, yp_), "IDAInit");
      check(IDASetUserData(memory_, this), "IDASetUserData");
      configure();
      initialized_ = true;
    } else {
      check(IDAReInit(memory_, t, y_, yp_), "IDAReInit");
    }
    if (m_ > 0) {
      clear_message();
      // IDACalcIC's Newton iteration takes its scale from the time to the first output:
      // a short one, as a stiff start needs (the engine's z is consistent already, to its
      // algebraic_tolerance; IDA's own start is what this makes sure of).
      const double first =
          settings_.initial_step > 0 ? settings_.initial_step : 1e-6 * std::max(1.0, std::abs(t));
      const int flag = IDACalcIC(memory_, IDA_YA_YDP_INIT, t + std::min(h_max, first));
      rethrow_block_failure();
      if (flag < 0) {
        throw SolverFailure(
            step_failure_text(t, "no consistent algebraic values (IDACalcIC failed)", message()),
            -1);
      }
      check(IDAGetConsistentIC(memory_, y_, yp_), "IDAGetConsistentIC");
    }
    started(t, n_ + m_);
  }

  void configure() {
    const int size = n_ + m_;
    // atol per state as given; the algebraic variables take the smallest of it.
    const std::vector<double>& atol = settings_.atol;
    absolute_ = N_VNew_Serial(size, context_);
    double* a = N_VGetArrayPointer(absolute_);
    for (int i = 0; i < size; ++i) {
      a[i] = atol.size() == 1 ? atol.front()
             : i < n_         ? atol[static_cast<std::size_t>(i)]
                              : *std::min_element(atol.begin(), atol.end());
    }
    check(IDASVtolerances(memory_, settings_.rtol, absolute_), "IDASVtolerances");
    differential_ = N_VNew_Serial(size, context_);
    double* id = N_VGetArrayPointer(differential_);
    for (int i = 0; i < size; ++i) id[i] = i < n_ ? 1.0 : 0.0;
    check(IDASetId(memory_, differential_), "IDASetId");
    check(IDASetSuppressAlg(memory_, SUNTRUE), "IDASetSuppressAlg");
    configure_linear_solver();
    check(IDASetLinearSolver(memory_, linear_, matrix_), "IDASetLinearSolver");
    check(IDASetJacFn(memory_, &IdaSolver::jacobian), "IDASetJacFn");
    if (std::isfinite(settings_.max_step)) {
      check(IDASetMaxStep(memory_, settings_.max_step), "IDASetMaxStep");
    }
    if (settings_.initial_step > 0) {
      check(IDASetInitStep(memory_, settings_.initial_step), "IDASetInitStep");
    }
    if (settings_.max_order > 0) {
      check(IDASetMaxOrd(memory_, std::min(settings_.max_order, 5)), "IDASetMaxOrd");
    }
    check(IDASetMaxErrTestFails(memory_, settings_.max_rejections), "IDASetMaxErrTestFails");
  }

  // The pattern of the Jacobian (dense where the system gives none), its groups, and the
  // matrix and linear solver it suits.
  void configure_linear_solver() {
    const int size = n_ + m_;
    const JacobianSparsity* given = system_->residual_sparsity();
    sparsity_ = given != nullptr && given->size == size ? *given : dense_sparsity(size);
    groups_ = independent_columns(sparsity_);
    const LinearAlgebra made =
        make_linear_algebra(y_, size, static_cast<long>(sparsity_.rows.size()), context_);
    matrix_ = made.matrix;
    linear_ = made.solver;
    sparse_ = made.sparse;
    values_.resize(sparsity_.rows.size());
    steps_.resize(static_cast<std::size_t>(size));
  }

  static int jacobian(double t, double c_j, N_Vector y, N_Vector yp, N_Vector r, SUNMatrix J,
                      void* self, N_Vector tmp1, N_Vector tmp2, N_Vector tmp3) {
    return static_cast<IdaSolver*>(self)->difference_quotients(t, c_j, y, yp, r, J, tmp1, tmp2,
                                                               tmp3);
  }

  // dF/dy + c_j dF/dy' by forward differences, a group of columns no row has two of per
  // evaluation, with IDA's own increments (y_j and y'_j moved together, by inc and c_j inc)
  // but for one safeguard: an increment lost in the rounding of the residual (z = 0 beside
  // terms of order 1 in a conservation law, with an atol of 1e-16) reads as a zero column,
  // a singular matrix; such a column is taken again with an increment a thousand times
  // larger, up to sqrt(eps) max(1, |y_j|).
  int difference_quotients(double t, double c_j, N_Vector y_vector, N_Vector yp_vector,
                           N_Vector r_vector, SUNMatrix J, N_Vector weights, N_Vector,
                           N_Vector trial_r) {
    if (IDAGetErrWeights(memory_, weights) != IDA_SUCCESS) return -1;
    double h = 0;
    IDAGetCurrentStep(memory_, &h);
    const double root = std::sqrt(std::numeric_limits<double>::epsilon());
    double* y = N_VGetArrayPointer(y_vector);
    double* yp = N_VGetArrayPointer(yp_vector);
    const double* r = N_VGetArrayPointer(r_vector);
    const double* w = N_VGetArrayPointer(weights);
    const double* rt = N_VGetArrayPointer(trial_r);
    const std::vector<int>& starts = sparsity_.column_starts;
    const std::vector<int>& rows = sparsity_.rows;
    std::vector<int> columns, again;
    for (const std::vector<int>& group : groups_) {
      columns = group;
      for (int j : columns) {
        const std::size_t c = static_cast<std::size_t>(j);
        steps_[c] = std::max(root * std::max(std::abs(y[j]), std::abs(h * yp[j])), 1 / w[j]);
      }
      while (!columns.empty()) {
        std::vector<double> saved_y, saved_yp;
        for (int j : columns) {
          saved_y.push_back(y[j]);
          saved_yp.push_back(yp[j]);
          const double y_j = y[j];
          y[j] = y_j + steps_[static_cast<std::size_t>(j)];
          steps_[static_cast<std::size_t>(j)] = y[j] - y_j;  // exactly as taken
          yp[j] += c_j * steps_[static_cast<std::size_t>(j)];
        }
        const int status = residual(t, y_vector, yp_vector, trial_r, this);
        for (std::size_t k = 0; k < columns.size(); ++k) {
          y[columns[k]] = saved_y[k];
          yp[columns[k]] = saved_yp[k];
        }
        if (status != 0) return -1;
        ++stats_.evaluations;
        again.clear();
        for (int j : columns) {
          const std::size_t c = static_cast<std::size_t>(j);
          bool moved = false;
          for (int k = starts[c]; k < starts[c + 1]; ++k) {
            const int i = rows[static_cast<std::size_t>(k)];
            values_[static_cast<std::size_t>(k)] = (rt[i] - r[i]) / steps_[c];
            moved |= rt[i] != r[i];
          }
          const double largest = root * std::max(1.0, std::abs(y[j]));
          if (!moved && steps_[c] < largest) {
            steps_[c] = std::min(1000 * steps_[c], largest);
            again.push_back(j);
          }
        }
        columns.swap(again);
      }
    }
    fill_matrix(J, sparse_, sparsity_, values_.data());
    return 0;
  }

  // The state (a continuous one: an algebraic variable has no block state to name) whose
  // weighted local error estimate is the largest; else the largest against its tolerance.
  int worst_state() const override {
    return worst_state_of(memory_, y_, IDAGetEstLocalErrors, IDAGetErrWeights);
  }

  std::string why(int flag) const override {
    switch (flag) {
      case IDA_TOO_MUCH_WORK:
        return "too many steps";
      case IDA_TOO_MUCH_ACC:
        return "rtol and atol ask for more accuracy than the arithmetic has";
      case IDA_ERR_FAIL:
        return "the error test failed repeatedly (or with the step at its minimum)";
      case IDA_CONV_FAIL:
        return "the Newton iteration failed to converge repeatedly (a constraint without a "
               "root near its last value, or a discontinuity)";
      case IDA_LSETUP_FAIL:
      case IDA_LSOLVE_FAIL:
        return "the linear solver failed (a singular Jacobian: a constraint that does not fix "
               "its variable, or of index 2)";
      case IDA_ILL_INPUT:
        return "a setting IDA cannot take";
      default:
        return "IDA error " + std::to_string(flag);
    }
  }

  void count() {
    long steps = 0, residuals = 0, jacobian_residuals = 0, jacobians = 0, setups = 0,
         error_fails = 0, convergence_fails = 0;
    IDAGetNumSteps(memory_, &steps);
    IDAGetNumResEvals(memory_, &residuals);
    IDAGetNumLinResEvals(memory_, &jacobian_residuals);
    IDAGetNumJacEvals(memory_, &jacobians);
    IDAGetNumLinSolvSetups(memory_, &setups);
    IDAGetNumErrTestFails(memory_, &error_fails);
    IDAGetNumNonlinSolvConvFails(memory_, &convergence_fails);
    add_counts({steps, error_fails + convergence_fails, residuals + jacobian_residuals, jacobians,
                setups});
  }

  static void check(int flag, const char* call) {
    if (flag < 0) throw SolverFailure(std::string("ida: ") + call + " failed", -1);
  }

  void release() {
    if (memory_ != nullptr) IDAFree(&memory_);
    if (linear_ != nullptr) SUNLinSolFree(linear_);
    if (matrix_ != nullptr) SUNMatDestroy(matrix_);
    for (N_Vector v : {y_, yp_, absolute_, differential_}) {
      if (v != nullptr) N_VDestroy(v);
    }
  }

  int n_;
  int m_ = 0;  // algebraic variables
  SolverSettings settings_;
  void* memory_ = nullptr;
  N_Vector y_ = nullptr, yp_ = nullptr, absolute_ = nullptr, differential_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_ = nullptr;
  OdeSystem* system_ = nullptr;
  // The Jacobian's pattern over y = (x, z), its groups of columns, and its values in the
  // pattern's order; a sparse matrix or not.
  JacobianSparsity sparsity_;
  std::vector<std::vector<int>> groups_;
  std::vector<double> values_, steps_;
  bool sparse_ = false;
  bool initialized_ = false;
};

}  // namespace

std::unique_ptr<Solver> make_ida(std::string_view name, int n, const SolverSettings& settings) {
  if (name != "ida") return nullptr;
  return std::make_unique<IdaSolver>(std::max(n, 1), settings);
}

}  // namespace blockflow::detail
