// rosenbrock23: the L-stable Rosenbrock (W-)method of Shampine and Reichelt (MATLAB's
// ode23s), order 2 with a third-order error estimate, for stiff systems.
//
//   W = I - h·d·J,  d = 1/(2 + √2),  J ≈ ∂f/∂x, T ≈ ∂f/∂t (a finite difference)
//   k1 = W⁻¹ (f(t, x) + h·d·T)
//   k2 = W⁻¹ (f(t + h/2, x + h/2·k1) - k1) + k1
//   x1 = x + h·k2
//   k3 = W⁻¹ (f(t + h, x1) - e32·(k2 - F1) - 2·(k1 - F0) + h·d·T),  e32 = 6 + √2
//   error ≈ h/6·(k1 - 2·k2 + k3)
//
// J (solver_jacobian.h: the blocks' own partials where they give them, else forward
// differences by groups of states) and T are computed once per step and kept through its
// rejected attempts; W is factorised (PartialPivLU) once per attempt and used for all three
// stages.
#include <optional>

#include <Eigen/LU>

#include "runge_kutta.h"
#include "solver_jacobian.h"

namespace blockflow::detail {
namespace {

using Map = Eigen::Map<Eigen::VectorXd>;

class Rosenbrock23 final : public Solver {
 public:
  Rosenbrock23(int n, const SolverSettings& settings)
      : control_(settings, n, 3),
        J_(n, n),
        W_(n, n),
        T_(n),
        f0_(n),
        f1_(n),
        f2_(n),
        k1_(n),
        k2_(n),
        k3_(n),
        x0_(n),
        x1_(n),
        stage_(n),
        err_(n) {}
  std::string_view name() const override { return "rosenbrock23"; }
  bool error_controlled() const override { return true; }

  double step(OdeSystem& f, double t, double h_max, std::span<double> x) override {
    const Eigen::Index n = static_cast<Eigen::Index>(x.size());
    Map state(x.data(), n);
    auto eval = [&](double s, const double* y, double* dy) {
      f.derivatives(s, y, dy, false);
      ++stats_.evaluations;
    };
    f.derivatives(t, x.data(), f0_.data(), true);
    ++stats_.evaluations;
    double h =
        control_.propose(h_max, [&] { return first_step(eval, t, x, f0_, control_, 3, h_max); });
    jacobian(f, eval, t, state);

    const double d = 1 / (2 + std::sqrt(2.0)), e32 = 6 + std::sqrt(2.0);
    for (;;) {
      W_ = -(h * d) * J_;
      W_.diagonal().array() += 1;
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(W_);
      ++stats_.factorizations;
      k1_ = lu.solve(f0_ + (h * d) * T_);
      stage_ = state + (h / 2) * k1_;
      eval(t + h / 2, stage_.data(), f1_.data());
      k2_ = lu.solve(f1_ - k1_) + k1_;
      x1_ = state + h * k2_;
      eval(t + h, x1_.data(), f2_.data());
      k3_ = lu.solve(f2_ - e32 * (k2_ - f1_) - 2 * (k1_ - f0_) + (h * d) * T_);
      err_ = (h / 6) * (k1_ - 2 * k2_ + k3_);
      if (control_.judge(t, h, h_max, err_, x, x1_)) {
        x0_ = state;
        h_ = h;
        state = x1_;
        ++stats_.accepted;
        return h;
      }
      ++stats_.rejected;
    }
  }

  // x(t0 + θh) = x0 + h·(θ(1-θ)/(1-2d)·k1 + θ(θ-2d)/(1-2d)·k2): second order, continuous.
  void interpolate(double theta, std::span<double> out) const override {
    const double d = 1 / (2 + std::sqrt(2.0));
    const double a = theta * (1 - theta) / (1 - 2 * d), b = theta * (theta - 2 * d) / (1 - 2 * d);
    for (Eigen::Index i = 0; i < x0_.size(); ++i) out[i] = x0_[i] + h_ * (a * k1_[i] + b * k2_[i]);
  }

  void restart() override { control_.restart(); }

 private:
  // J at (t, x), its difference quotients forward from f0 = f(t, x).
  template <typename Eval>
  void jacobian(OdeSystem& f, Eval& eval, double t, const Map& x) {
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    if (!jacobian_ || &jacobian_->system() != &f) {
      jacobian_.emplace(f);
      values_.resize(jacobian_->sparsity().rows.size());
    }
    auto increment = [&](int j) { return root_eps * std::max(std::abs(x[j]), 1e-5); };
    auto evaluate = [&](double* perturbed, double* f_perturbed) {
      f.derivatives(t, perturbed, f_perturbed, false);
      return true;
    };
    stats_.evaluations += jacobian_
                              ->compute(t, x.data(), f0_.data(), stage_.data(), f1_.data(),
                                        increment, evaluate, values_.data())
                              .evaluations;
    const JacobianSparsity& sparsity = jacobian_->sparsity();
    J_.setZero();
    for (int j = 0; j < sparsity.size; ++j) {
      for (int k = sparsity.column_starts[static_cast<std::size_t>(j)];
           k < sparsity.column_starts[static_cast<std::size_t>(j) + 1]; ++k) {
        J_(sparsity.rows[static_cast<std::size_t>(k)], j) = values_[static_cast<std::size_t>(k)];
      }
    }
    const double dt = root_eps * std::max(std::abs(t), 1e-5);
    eval(t + dt, x.data(), f1_.data());
    T_ = (f1_ - f0_) / dt;
    ++stats_.jacobians;
  }

  StepControl control_;
  std::optional<SolverJacobian> jacobian_;  // the system's, formed at its first step
  std::vector<double> values_;              // J's, in its sparsity's order
  Eigen::MatrixXd J_, W_;
  Eigen::VectorXd T_, f0_, f1_, f2_, k1_, k2_, k3_, x0_, x1_, stage_, err_;
  double h_ = 0;
};

}  // namespace

std::unique_ptr<Solver> make_rosenbrock(std::string_view name, int n,
                                        const SolverSettings& settings) {
  if (name == "rosenbrock23") return std::make_unique<Rosenbrock23>(n, settings);
  return nullptr;
}

}  // namespace blockflow::detail
