// The fixed-step explicit Runge-Kutta family: euler (order 1), heun (2), rk4 (4).
#include "blockflow/solver.h"

#include <Eigen/Core>

namespace blockflow {
namespace {

using Vector = Eigen::VectorXd;
using Map = Eigen::Map<Eigen::VectorXd>;

class Euler final : public Solver {
 public:
  explicit Euler(int n) : k1_(n) {}
  std::string_view name() const override { return "euler"; }
  double step(OdeSystem& f, double t, double h, std::span<double> x) override {
    Map state(x.data(), static_cast<Eigen::Index>(x.size()));
    f.derivatives(t, x.data(), k1_.data(), true);
    state += h * k1_;
    evaluations_ += 1;
    return h;
  }

 private:
  Vector k1_;
};

// Heun's method (explicit trapezoid).
class Heun final : public Solver {
 public:
  explicit Heun(int n) : k1_(n), k2_(n), stage_(n) {}
  std::string_view name() const override { return "heun"; }
  double step(OdeSystem& f, double t, double h, std::span<double> x) override {
    Map state(x.data(), static_cast<Eigen::Index>(x.size()));
    f.derivatives(t, x.data(), k1_.data(), true);
    stage_ = state + h * k1_;
    f.derivatives(t + h, stage_.data(), k2_.data(), false);
    state += (h / 2) * (k1_ + k2_);
    evaluations_ += 2;
    return h;
  }

 private:
  Vector k1_, k2_, stage_;
};

// The classical fourth-order Runge-Kutta method.
class Rk4 final : public Solver {
 public:
  explicit Rk4(int n) : k1_(n), k2_(n), k3_(n), k4_(n), stage_(n) {}
  std::string_view name() const override { return "rk4"; }
  double step(OdeSystem& f, double t, double h, std::span<double> x) override {
    Map state(x.data(), static_cast<Eigen::Index>(x.size()));
    f.derivatives(t, x.data(), k1_.data(), true);
    stage_ = state + (h / 2) * k1_;
    f.derivatives(t + h / 2, stage_.data(), k2_.data(), false);
    stage_ = state + (h / 2) * k2_;
    f.derivatives(t + h / 2, stage_.data(), k3_.data(), false);
    stage_ = state + h * k3_;
    f.derivatives(t + h, stage_.data(), k4_.data(), false);
    state += (h / 6) * (k1_ + 2 * k2_ + 2 * k3_ + k4_);
    evaluations_ += 4;
    return h;
  }

 private:
  Vector k1_, k2_, k3_, k4_, stage_;
};

}  // namespace

std::unique_ptr<Solver> make_solver(std::string_view name, int n) {
  if (name == "euler") return std::make_unique<Euler>(n);
  if (name == "heun") return std::make_unique<Heun>(n);
  if (name == "rk4") return std::make_unique<Rk4>(n);
  return nullptr;
}

std::vector<std::string> solver_names() {
  return {"euler", "heun", "rk4"};
}

}  // namespace blockflow
