// What the error-controlled solvers share: the weighted error norm, the step-size
// controller and the choice of a first step.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include <Eigen/Core>

#include "blockflow/solver.h"

namespace blockflow::detail {

class StepControl {
 public:
  // `order`: the order of the embedded (lower-order) estimate plus one, which sets how the
  // error scales with the step.
  StepControl(const SolverSettings& settings, int state_size, int order);

  // RMS of err_i / (atol_i + rtol·max(|x0_i|, |x1_i|)); NaN when err has a NaN.
  double norm(const Eigen::VectorXd& err, std::span<const double> x0,
              const Eigen::VectorXd& x1) const;
  // The state whose weighted error is largest (for failure messages).
  int worst(const Eigen::VectorXd& err, std::span<const double> x0,
            const Eigen::VectorXd& x1) const;

  // The step to try now, at most h_max; `first` the automatic choice, when needed.
  template <typename FirstStep>
  double propose(double h_max, FirstStep first) {
    if (proposal_ <= 0) {
      proposal_ = settings_.initial_step > 0 ? settings_.initial_step : first();
    }
    return std::min({proposal_, h_max, settings_.max_step});
  }
  // Judges an attempt of h from (t, x0) to x1 with error estimate err: true if accepted
  // (the next proposal then follows from a PI controller, Gustafsson's gains); else h becomes
  // the step to retry with. Throws SolverFailure when no step will do.
  bool judge(double t, double& h, double h_max, const Eigen::VectorXd& err,
             std::span<const double> x0, const Eigen::VectorXd& x1);

  // Forgets the proposal and the error history (Solver::restart). Not keeping the proposal
  // matters: a step as long as the ball's last fall would pass over its next, shorter,
  // flight with no sign change at its ends or stages, and the ball through the floor.
  void restart() {
    proposal_ = 0;
    previous_error_ = 1e-4;
    rejections_in_a_row_ = 0;
  }

  // The weight atol_i + rtol·|x_i| (for the automatic first step).
  double scale(int i, double x) const {
    const double atol = settings_.atol.size() == 1 ? settings_.atol[0] : settings_.atol[i];
    return atol + settings_.rtol * std::abs(x);
  }

 private:
  void accepted(double h, double error, bool clipped);
  double rejected(double t, double h, double error, int worst_state);

  SolverSettings settings_;
  int order_;
  double proposal_ = 0;
  double previous_error_ = 1e-4;
  int rejections_in_a_row_ = 0;
};

// Hairer and Wanner's starting step: from the size of x and f(t, x), and of f one small
// Euler step later. `f(t, x, dx)` evaluates the derivatives.
template <typename F>
double first_step(F f, double t, std::span<const double> x, const Eigen::VectorXd& f0,
                  const StepControl& control, int order, double h_max) {
  const Eigen::Index n = f0.size();
  double d0 = 0, d1 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = control.scale(static_cast<int>(i), x[i]);
    d0 += (x[i] / s) * (x[i] / s);
    d1 += (f0[i] / s) * (f0[i] / s);
  }
  d0 = std::sqrt(d0 / n);
  d1 = std::sqrt(d1 / n);
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, h_max);
  Eigen::VectorXd x1(n), f1(n);
  for (Eigen::Index i = 0; i < n; ++i) x1[i] = x[i] + h0 * f0[i];
  f(t + h0, x1.data(), f1.data());
  double d2 = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = control.scale(static_cast<int>(i), x[i]);
    d2 += ((f1[i] - f0[i]) / s) * ((f1[i] - f0[i]) / s);
  }
  d2 = std::sqrt(d2 / n) / h0;
  const double d = std::max(d1, d2);
  const double h1 = d <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / d, 1.0 / order);
  return std::min(100 * h0, h1);
}

}  // namespace blockflow::detail
