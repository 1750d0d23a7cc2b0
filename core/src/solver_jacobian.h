// df/dx as the stiff solvers form it (cvode, rosenbrock23): the columns the system gives
// from its blocks' own partial derivatives (OdeSystem::jacobian), and forward difference
// quotients for the others, one evaluation per group of columns no derivative reads two of
// (jacobian_sparsity.h). The values are in the sparsity's order; a dense solver scatters them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "blockflow/solver.h"
#include "jacobian_sparsity.h"

namespace blockflow::detail {

class SolverJacobian {
 public:
  // A system without a sparsity is taken as dense.
  explicit SolverJacobian(OdeSystem& system) : system_(system) {
    const JacobianSparsity* given = system.jacobian_sparsity();
    sparsity_ = given != nullptr ? *given : dense_sparsity(system.size());
    all_groups_ = independent_columns(sparsity_);
    const std::span<const int> analytic = system.analytic_columns();
    std::vector<char> given_column(static_cast<std::size_t>(sparsity_.size), 0);
    for (int j : analytic) given_column[static_cast<std::size_t>(j)] = 1;
    analytic_ = !analytic.empty();
    // The others' groups, without the given columns' rows in the way.
    JacobianSparsity rest = sparsity_;
    rest.rows.clear();
    for (int j = 0; j < rest.size; ++j) {
      rest.column_starts[static_cast<std::size_t>(j)] = static_cast<int>(rest.rows.size());
      if (given_column[static_cast<std::size_t>(j)]) continue;
      rest.rows.insert(rest.rows.end(), sparsity_.rows.begin() + column_start(j),
                       sparsity_.rows.begin() + column_start(j + 1));
    }
    rest.column_starts.back() = static_cast<int>(rest.rows.size());
    for (std::vector<int>& group : independent_columns(rest)) {
      std::erase_if(group, [&](int j) { return given_column[static_cast<std::size_t>(j)] != 0; });
      if (!group.empty()) other_groups_.push_back(std::move(group));
    }
  }

  const JacobianSparsity& sparsity() const { return sparsity_; }
  int column_start(int j) const { return sparsity_.column_starts[static_cast<std::size_t>(j)]; }
  // Whether it does better than a difference quotient per column.
  bool saves_evaluations() const {
    return analytic_ || all_groups_.size() < static_cast<std::size_t>(sparsity_.size);
  }

  // The system that jacobian_sparsity() and analytic_columns() came from.
  const OdeSystem& system() const { return system_; }

  struct Outcome {
    long evaluations = 0;  // of f, made (the system's own at (t, x) included)
    bool formed = true;    // false: an evaluation failed
  };
  // df/dx at (t, x), f = f(t, x), into `values`. `increment(j)` is column j's difference
  // step; `evaluate(perturbed, f_perturbed)` evaluates f at t and returns false if it failed.
  // `perturbed` and `f_perturbed` are the caller's workspace, size() long.
  template <typename Increment, typename Evaluate>
  Outcome compute(double t, const double* x, const double* f, double* perturbed,
                  double* f_perturbed, Increment increment, Evaluate evaluate, double* values) {
    Outcome outcome;
    long& evaluations = outcome.evaluations;
    const std::vector<std::vector<int>>* groups = &all_groups_;
    if (analytic_) {
      ++evaluations;  // the system evaluates at (t, x) for its blocks' partials
      if (system_.jacobian(t, x, values)) groups = &other_groups_;
    }
    const int n = sparsity_.size;
    std::copy(x, x + n, perturbed);
    steps_.resize(static_cast<std::size_t>(n));
    for (const std::vector<int>& group : *groups) {
      for (int j : group) {
        perturbed[j] = x[j] + increment(j);
        steps_[static_cast<std::size_t>(j)] = perturbed[j] - x[j];  // exactly as taken
      }
      if (!evaluate(perturbed, f_perturbed)) {
        outcome.formed = false;
        return outcome;
      }
      ++evaluations;
      for (int j : group) {
        const double inverse = 1 / steps_[static_cast<std::size_t>(j)];
        for (int k = column_start(j); k < column_start(j + 1); ++k) {
          const int i = sparsity_.rows[static_cast<std::size_t>(k)];
          values[k] = (f_perturbed[i] - f[i]) * inverse;
        }
        perturbed[j] = x[j];
      }
    }
    return outcome;
  }

 private:
  OdeSystem& system_;
  JacobianSparsity sparsity_;
  std::vector<std::vector<int>> all_groups_;    // every column
  std::vector<std::vector<int>> other_groups_;  // the columns the system does not give
  bool analytic_ = false;
  std::vector<double> steps_;
};

}  // namespace blockflow::detail
