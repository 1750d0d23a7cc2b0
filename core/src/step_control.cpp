#include "step_control.h"

#include <sstream>

namespace blockflow::detail {

StepControl::StepControl(const SolverSettings& settings, int state_size, int order)
    : settings_(settings), order_(order) {
  if (settings_.atol.size() != 1 && static_cast<int>(settings_.atol.size()) != state_size) {
    settings_.atol.assign(1, settings_.atol.empty() ? 1e-9 : settings_.atol[0]);
  }
}

double StepControl::norm(const Eigen::VectorXd& err, std::span<const double> x0,
                         const Eigen::VectorXd& x1) const {
  double sum = 0;
  for (Eigen::Index i = 0; i < err.size(); ++i) {
    const double s = scale(static_cast<int>(i), std::max(std::abs(x0[i]), std::abs(x1[i])));
    sum += (err[i] / s) * (err[i] / s);
  }
  return err.size() > 0 ? std::sqrt(sum / static_cast<double>(err.size())) : 0.0;
}

int StepControl::worst(const Eigen::VectorXd& err, std::span<const double> x0,
                       const Eigen::VectorXd& x1) const {
  int worst = -1;
  double largest = -1;
  for (Eigen::Index i = 0; i < err.size(); ++i) {
    const double s = scale(static_cast<int>(i), std::max(std::abs(x0[i]), std::abs(x1[i])));
    const double e =
        std::isfinite(err[i]) ? std::abs(err[i] / s) : std::numeric_limits<double>::infinity();
    if (e > largest) {
      largest = e;
      worst = static_cast<int>(i);
    }
  }
  return worst;
}

bool StepControl::judge(double t, double& h, double h_max, const Eigen::VectorXd& err,
                        std::span<const double> x0, const Eigen::VectorXd& x1) {
  const double error = norm(err, x0, x1);
  if (error <= 1) {
    accepted(h, error, h >= h_max);
    return true;
  }
  h = rejected(t, h, error, worst(err, x0, x1));
  return false;
}

void StepControl::accepted(double h, double error, bool clipped) {
  rejections_in_a_row_ = 0;
  const double alpha = 0.7 / order_, beta = 0.4 / order_;
  const double e = std::max(error, 1e-10);
  double factor = 0.9 * std::pow(e, -alpha) * std::pow(previous_error_, beta);
  factor = std::clamp(factor, 0.2, 5.0);
  previous_error_ = e;
  // A step shortened to land on a hit says nothing about the step the error allows:
  // keep the earlier proposal if it was longer.
  const double next = h * factor;
  proposal_ = clipped ? std::max(next, proposal_) : next;
}

double StepControl::rejected(double t, double h, double error, int worst_state) {
  ++rejections_in_a_row_;
  const double factor =
      std::isfinite(error) ? std::clamp(0.9 * std::pow(error, -1.0 / order_), 0.2, 0.9) : 0.25;
  const double next = h * factor;
  const double minimum = 16 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
  std::ostringstream why;
  why.precision(17);
  if (rejections_in_a_row_ > settings_.max_rejections) {
    why << rejections_in_a_row_ << " rejected steps in a row at t = " << t;
    throw SolverFailure(why.str(), worst_state);
  }
  if (next < minimum) {
    why << "step size " << next << " is below the minimum " << minimum << " at t = " << t;
    throw SolverFailure(why.str(), worst_state);
  }
  proposal_ = next;
  return next;
}

}  // namespace blockflow::detail
