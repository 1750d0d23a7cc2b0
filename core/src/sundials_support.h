// What the SUNDIALS solvers (cvode_solver.cpp, ida_solver.cpp) share: the engine's smallest
// step, when a step starts where the last ended, how a failed step reads, and the linear
// algebra of their Newton iterations.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <new>
#include <span>
#include <string>
#include <utility>
#include <vector>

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

// A Newton iteration's matrix and its linear solver (the caller frees both).
struct LinearAlgebra {
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  bool sparse = false;
};

// For a Jacobian of `size` unknowns with `nonzeros` entries where its pattern is known (else
// 0): from 50 unknowns, one at most a quarter full is factorised by KLU's sparse LU; else, and
// below it (where a dense LU costs little, and KLU's ordering more), by a dense LU.
inline LinearAlgebra make_linear_algebra(N_Vector y, int size, long nonzeros, SUNContext context) {
  LinearAlgebra made;
  made.sparse = nonzeros > 0 && size >= 50 && 4 * nonzeros <= static_cast<long>(size) * size;
  if (made.sparse) {
    made.matrix = SUNSparseMatrix(size, size, nonzeros, CSC_MAT, context);
    if (made.matrix != nullptr) made.solver = SUNLinSol_KLU(y, made.matrix, context);
  } else {
    made.matrix = SUNDenseMatrix(size, size, context);
    if (made.matrix != nullptr) made.solver = SUNLinSol_Dense(y, made.matrix, context);
  }
  if (made.matrix == nullptr || made.solver == nullptr) {
    if (made.matrix != nullptr) SUNMatDestroy(made.matrix);
    throw std::bad_alloc();
  }
  return made;
}

// A Jacobian's values, in its sparsity's order, into J: SUNDIALS zeroes a matrix before it
// asks for it, a sparse one's pattern and all.
inline void fill_matrix(SUNMatrix J, bool sparse, const JacobianSparsity& sparsity,
                        const double* values) {
  const std::vector<int>& starts = sparsity.column_starts;
  const std::vector<int>& rows = sparsity.rows;
  if (sparse) {
    std::copy(starts.begin(), starts.end(), SUNSparseMatrix_IndexPointers(J));
    std::copy(rows.begin(), rows.end(), SUNSparseMatrix_IndexValues(J));
    std::copy(values, values + rows.size(), SUNSparseMatrix_Data(J));
    return;
  }
  for (int j = 0; j < sparsity.size; ++j) {
    double* column = SUNDenseMatrix_Column(J, j);
    for (int k = starts[static_cast<std::size_t>(j)]; k < starts[static_cast<std::size_t>(j) + 1];
         ++k) {
      column[rows[static_cast<std::size_t>(k)]] = values[k];
    }
  }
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

// What cvode and ida share as solvers: the bookkeeping around one step of the library's,
// its dense output, a block's fault kept across the library's C frames, its messages, and
// its counters added up across restarts. A derived solver owns the library's memory.
class SundialsSolver : public Solver {
 public:
  bool error_controlled() const override { return true; }
  void restart() override { restart_ = true; }

  void interpolate(double theta, std::span<double> out) const override {
    const double t = theta >= 1 ? t_end_ : t_start_ + theta * (t_end_ - t_start_);
    if (dense_output(t, dense_) != 0) {
      throw SolverFailure(std::string(name()) + ": no dense output at t = " + number_17(t), -1);
    }
    const double* d = N_VGetArrayPointer(dense_);
    std::copy(d, d + states_, out.begin());
  }

 protected:
  explicit SundialsSolver(int states) : states_(states) {
    if (SUNContext_Create(nullptr, &context_) < 0) throw std::bad_alloc();
  }
  ~SundialsSolver() override {
    if (dense_ != nullptr) N_VDestroy(dense_);
    if (context_ != nullptr) SUNContext_Free(&context_);
  }
  SundialsSolver(const SundialsSolver&) = delete;
  SundialsSolver& operator=(const SundialsSolver&) = delete;

  // The library's reason for a failed step's flag, and the state most at fault (or -1).
  virtual std::string why(int flag) const = 0;
  virtual int worst_state() const = 0;
  // worst_weighted() of the library's estimates, from its getters of the local errors and
  // the error weights (CVodeGetEstLocalErrors, IDAGetErrWeights, ...), y the state.
  int worst_state_of(void* memory, N_Vector y, int (*local_errors)(void*, N_Vector),
                     int (*error_weights)(void*, N_Vector)) const {
    N_Vector error = N_VClone(y), weight = N_VClone(y);
    int worst = -1;
    if (local_errors(memory, error) == 0 && error_weights(memory, weight) == 0) {
      worst = worst_weighted(N_VGetArrayPointer(error), N_VGetArrayPointer(weight),
                             N_VGetArrayPointer(y), states_);
    }
    N_VDestroy(error);
    N_VDestroy(weight);
    return worst;
  }
  // The state at time t of the last step, into v (the library's GetDky); 0 on success.
  virtual int dense_output(double t, N_Vector v) const = 0;

  // Whether the step from (t, x) must start the library afresh: the first, after restart(),
  // or from a state the last step did not leave (the engine moved it to a located crossing,
  // or an event set it anew). `y`: the library's state after the last step.
  bool needs_start(double t, std::span<const double> x, const double* y) const {
    return !started_ || restart_ || !same_instant(t, t_end_) || !std::equal(x.begin(), x.end(), y);
  }
  // After a (re)initialisation at t: the library counts from here.
  void started(double t, int dense_size) {
    if (dense_ == nullptr) dense_ = N_VNew_Serial(dense_size, context_);
    if (dense_ == nullptr) throw std::bad_alloc();
    last_ = {};
    started_ = true;
    restart_ = false;
    t_end_ = t;
  }
  // After the library's step from t, which returned `flag` and reached `reached`, its state
  // y: a block's fault thrown again as it was, a failed or too short step thrown as a
  // SolverFailure, or x set from y and the step's length returned.
  double finish_step(int flag, double t, double h_max, double reached, const double* y,
                     std::span<double> x) {
    rethrow_block_failure();
    if (flag < 0) {
      started_ = false;
      throw SolverFailure(step_failure_text(t, why(flag), message_), worst_state());
    }
    if (step_too_small(t, reached, t + h_max)) {
      started_ = false;
      throw_step_too_small(t, reached, worst_state());
    }
    std::copy(y, y + states_, x.begin());
    t_start_ = t;
    t_end_ = reached;
    return reached - t;
  }
  // In a callback of the library's: nothing is evaluated once a block has thrown (a
  // fixed-point iteration would take a failure as one it can recover from by a smaller
  // step, moving the time the fault is reported at).
  bool block_failed() const { return failure_ != nullptr; }
  // Called in a callback's catch: the block's fault kept for finish_step(); returns the
  // library's "unrecoverable".
  int keep_block_failure() {
    failure_ = std::current_exception();
    return -1;
  }
  void rethrow_block_failure() {
    if (!failure_) return;
    started_ = false;
    std::rethrow_exception(std::exchange(failure_, nullptr));
  }
  // The library's error handler (user data: this object): its message goes into the
  // failure the engine reports, not to stderr.
  static void keep_message(int, const char*, const char* function, char* message, void* self) {
    try {  // nothing thrown through the library's C frames
      static_cast<SundialsSolver*>(self)->message_ = std::string(function) + ": " + message;
    } catch (...) {
    }
  }
  void clear_message() { message_.clear(); }
  const std::string& message() const { return message_; }
  // The library's counters since its last (re)initialisation: the run's totals add up the
  // segments.
  void add_counts(const SolverStats& now) {
    stats_.accepted += now.accepted - last_.accepted;
    stats_.rejected += now.rejected - last_.rejected;
    stats_.evaluations += now.evaluations - last_.evaluations;
    stats_.jacobians += now.jacobians - last_.jacobians;
    stats_.factorizations += now.factorizations - last_.factorizations;
    last_ = now;
  }

  SUNContext context_ = nullptr;

 private:
  int states_;
  N_Vector dense_ = nullptr;
  std::exception_ptr failure_;
  std::string message_;
  bool started_ = false, restart_ = false;
  double t_start_ = 0, t_end_ = 0;  // the last step
  SolverStats last_;                // the library's counters at the last step, since its start
};

}  // namespace blockflow::detail
