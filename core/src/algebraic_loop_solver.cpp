#include "algebraic_loop_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "blockflow/error.h"

namespace blockflow::detail {

AlgebraicLoopSolver::AlgebraicLoopSolver(const CompiledModel& model, const AlgebraicLoop& loop,
                                         std::vector<Member> members, double* signals,
                                         const Block** faulty, const GivenAlgebraic* given)
    : loop_(loop),
      members_(std::move(members)),
      signals_(signals),
      tolerance_(model.algebraic_tolerance),
      max_iterations_(model.algebraic_iterations),
      faulty_(faulty),
      given_(given) {
  for (int b : loop.blocks) {
    const int first = static_cast<int>(cuts_.size());
    for (std::size_t c = 0; c < loop.cuts.size(); ++c) {
      const PortRef& cut = loop.cuts[c];
      if (cut.block != b) continue;
      cuts_.push_back(model.blocks[b].outputs[cut.port]);
      const int residual = loop.residual_inputs[c];
      residuals_.push_back(residual < 0 ? SignalSlice{} : model.blocks[b].inputs[residual]);
    }
    writes_.emplace_back(first, static_cast<int>(cuts_.size()));
  }
  const auto n = static_cast<Eigen::Index>(loop.elements);
  z_.setZero(n);
  residual_.setZero(n);
  trial_.setZero(n);
  trial_residual_.setZero(n);
  step_.setZero(n);
}

void AlgebraicLoopSolver::pass(const Eigen::VectorXd& z, Eigen::VectorXd& residual) const {
  Eigen::Index e = 0;
  for (const SignalSlice& cut : cuts_) {
    std::copy_n(z.data() + e, cut.width, signals_ + cut.offset);
    e += cut.width;
  }
  e = 0;
  for (std::size_t m = 0; m < members_.size(); ++m) {
    Member& member = members_[m];
    try {
      member.block->output(member.context);
    } catch (...) {
      if (*faulty_ == nullptr) *faulty_ = member.block;
      throw;
    }
    for (int c = writes_[m].first; c < writes_[m].second; ++c) {
      const SignalSlice& cut = cuts_[static_cast<std::size_t>(c)];
      const SignalSlice& zeroed = residuals_[static_cast<std::size_t>(c)];
      for (int i = 0; i < cut.width; ++i, ++e) {
        residual[e] =
            zeroed.width > 0 ? signals_[zeroed.offset + i] : signals_[cut.offset + i] - z[e];
        signals_[cut.offset + i] = z[e];
      }
    }
  }
}

bool AlgebraicLoopSolver::converged(const Eigen::VectorXd& z,
                                    const Eigen::VectorXd& residual) const {
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (!(std::abs(residual[i]) <= tolerance_ * std::max(1.0, std::abs(z[i])))) return false;
  }
  return true;
}

void AlgebraicLoopSolver::factor_jacobian(const Eigen::VectorXd& z,
                                          const Eigen::VectorXd& residual) const {
  const Eigen::Index n = z.size();
  jacobian_.resize(n, n);
  trial_ = z;
  for (Eigen::Index j = 0; j < n; ++j) {
    // A step of about half the digits: the forward difference's truncation and rounding
    // errors balance there.
    const double h =
        std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(z[j]));
    trial_[j] = z[j] + h;
    pass(trial_, trial_residual_);
    jacobian_.col(j) = (trial_residual_ - residual) / (trial_[j] - z[j]);
    trial_[j] = z[j];
  }
  lu_.compute(jacobian_);
  have_jacobian_ = true;
}

void AlgebraicLoopSolver::algebraic_values(double* z) const {
  double* at = z + loop_.algebraic_offset;
  for (const SignalSlice& cut : cuts_) at = std::copy_n(signals_ + cut.offset, cut.width, at);
}

void AlgebraicLoopSolver::output(Context& context) const {
  if (given_->z != nullptr && loop_.algebraic_offset >= 0) {
    // A DAE solver's evaluation: one pass at its z, the residuals its g.
    const Eigen::Index n = z_.size();
    z_ = Eigen::Map<const Eigen::VectorXd>(given_->z + loop_.algebraic_offset, n);
    pass(z_, residual_);
    std::copy_n(residual_.data(), n, given_->g + loop_.algebraic_offset);
    return;
  }
  ++solves_;
  Eigen::Index e = 0;
  for (const SignalSlice& cut : cuts_) {
    std::copy_n(signals_ + cut.offset, cut.width, z_.data() + e);  // the last evaluation's
    e += cut.width;
  }
  pass(z_, residual_);
  bool fresh = false;  // the Jacobian is that of z_
  for (int k = 0; !converged(z_, residual_); ++k) {
    if (k == max_iterations_) fail(context, "did not converge", residual_, k);
    if (!have_jacobian_) {
      factor_jacobian(z_, residual_);
      fresh = true;
    }
    if (!lu_.isInvertible()) fail(context, "has a singular Jacobian", residual_, k);
    step_ = -lu_.solve(residual_);
    trial_ = z_ + step_;
    pass(trial_, trial_residual_);
    ++iterations_;
    // Newton's method with a Jacobian of this point doubles the digits at every step; with
    // one of an earlier point (an earlier solve's) it converges linearly: slower than two
    // digits per step, a new Jacobian here costs less than the steps it saves.
    const bool slow =
        !(trial_residual_.lpNorm<Eigen::Infinity>() <= 0.01 * residual_.lpNorm<Eigen::Infinity>());
    if (slow && !fresh) {
      have_jacobian_ = false;
      pass(z_, residual_);  // the signals back at z_
      continue;
    }
    if (slow &&
        !(trial_residual_.lpNorm<Eigen::Infinity>() < residual_.lpNorm<Eigen::Infinity>())) {
      // A step of this point's own Jacobian that gains nothing, at the level of rounding:
      // the residual is as small as the loop's arithmetic makes it.
      bool rounding = true;
      for (Eigen::Index i = 0; i < z_.size(); ++i) {
        rounding &= std::abs(step_[i]) <=
                    64 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(z_[i]));
      }
      if (rounding) {
        pass(z_, residual_);
        return;
      }
    }
    z_.swap(trial_);
    residual_.swap(trial_residual_);
    fresh = false;
  }
}

void AlgebraicLoopSolver::fail(const Context& context, const std::string& why,
                               const Eigen::VectorXd& residual, int iterations) const {
  std::ostringstream message;
  message.precision(17);
  if (!residual.allFinite()) {
    // Not the loop's fault, most often: what it reads has left the numbers (a state that
    // blew up under too long a step), and Newton's method has nothing to work on.
    message << "algebraic loop through " << loop_.names << " has a residual that is not finite "
            << "at t = " << context.time()
            << ": a NaN or an infinity reaches the loop (a state that blew up? an unstable "
               "step?) or comes out of one of its blocks";
    throw SimulationError(loop_.where, message.str(), context.time());
  }
  message << "algebraic loop through " << loop_.names << " " << why << " at t = " << context.time();
  message.precision(3);
  message << ": residual " << residual.lpNorm<Eigen::Infinity>() << " after " << iterations
          << " Newton iteration" << (iterations == 1 ? "" : "s") << " (algebraic_tolerance "
          << tolerance_ << ", algebraic_iterations " << max_iterations_ << ")";
  throw SimulationError(loop_.where, message.str(), context.time());
}

}  // namespace blockflow::detail
