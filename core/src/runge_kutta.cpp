// Explicit Runge-Kutta methods: fixed-step euler (order 1), heun (2), rk4 (4), and the
// error-controlled embedded pairs dopri5 (Dormand-Prince 5(4)) and bs23 (Bogacki-Shampine
// 3(2)).
#include <algorithm>
#include <array>

#include "runge_kutta.h"

namespace blockflow::detail {
namespace {

using Map = Eigen::Map<Eigen::VectorXd>;

// g++'s per-function optimisation switch; clang (the fuzz build) has none and would warn.
#if defined(__clang__)
#define BLOCKFLOW_NO_VECTORIZE
#else
#define BLOCKFLOW_NO_VECTORIZE [[gnu::optimize("no-tree-vectorize")]]
#endif

// Calls assign(i) for each state i of a part (see OdeSystemParts).
template <typename Assign>
void for_each_state(std::span<const StateRange> ranges, Assign&& assign) {
  for (const StateRange& r : ranges) {
    for (int i = r.begin; i < r.end; ++i) assign(static_cast<std::size_t>(i));
  }
}

class Euler final : public Solver {
 public:
  explicit Euler(int n) : k1_(n) {}
  std::string_view name() const override { return "euler"; }
  bool leaves_state_in_stage() const override { return true; }
  double step(OdeSystem& f, double t, double h, std::span<double> x) override {
    Map state(x.data(), static_cast<Eigen::Index>(x.size()));
    f.derivatives(t, x.data(), k1_.data(), true);
    state += h * k1_;
    if (double* s = f.stage_state()) std::copy(x.begin(), x.end(), s);
    stats_.evaluations += 1;
    stats_.accepted += 1;
    return h;
  }

 private:
  Eigen::VectorXd k1_;
};

// Heun's method (explicit trapezoid).
class Heun final : public Solver {
 public:
  explicit Heun(int n) : k1_(n), k2_(n), stage_(n) {}
  std::string_view name() const override { return "heun"; }
  bool leaves_state_in_stage() const override { return true; }
  BLOCKFLOW_NO_VECTORIZE double step(OdeSystem& f, double t, double h,
                                     std::span<double> state) override {
    if (OdeSystemParts* parts = f.parts()) return step_by_parts(*parts, f, t, h, state);
    const std::size_t n = state.size();
    double* x = state.data();
    double* s = f.stage_state();
    if (s == nullptr) s = stage_.data();
    const double* k1 = k1_.data();
    const double* k2 = k2_.data();
    f.derivatives(t, x, k1_.data(), true);
    for (std::size_t i = 0; i < n; ++i) s[i] = x[i] + h * k1[i];
    f.derivatives(t + h, s, k2_.data(), false);
    for (std::size_t i = 0; i < n; ++i) s[i] = x[i] += (h / 2) * (k1[i] + k2[i]);
    stats_.evaluations += 2;
    stats_.accepted += 1;
    return h;
  }

 private:
  // The same step, part after part, each state's arithmetic as above.
  double step_by_parts(OdeSystemParts& parts, OdeSystem& f, double t, double h,
                       std::span<double> state) {
    double* x = state.data();
    double* s = f.stage_state();
    if (s == nullptr) s = stage_.data();
    double *k1 = k1_.data(), *k2 = k2_.data();
    for (int p = 0, count = parts.count(); p < count; ++p) {
      const std::span<const StateRange> ranges = parts.states(p);
      parts.derivatives(p, 0, t, x, k1, true);
      for_each_state(ranges, [&](std::size_t i) { s[i] = x[i] + h * k1[i]; });
      parts.derivatives(p, 1, t + h, s, k2, false);
      for_each_state(ranges, [&](std::size_t i) { x[i] += (h / 2) * (k1[i] + k2[i]); });
    }
    // After every part: a later part's stages may have put back an earlier part's stage
    // values (see OdeSystemParts).
    std::copy(state.begin(), state.end(), s);
    stats_.evaluations += 2;
    stats_.accepted += 1;
    return h;
  }

  Eigen::VectorXd k1_, k2_, stage_;
};

// The classical fourth-order Runge-Kutta method. Plain loops: the states of a block diagram
// are few, and this is the engine's innermost loop. Up to four states the size is a
// template argument, so that the loops unroll (a servo has three).
class Rk4 final : public Solver {
 public:
  explicit Rk4(int n) : k1_(n), k2_(n), k3_(n), k4_(n), stage_(n) {}
  std::string_view name() const override { return "rk4"; }
  bool leaves_state_in_stage() const override { return true; }
  double step(OdeSystem& f, double t, double h, std::span<double> x) override {
    if (OdeSystemParts* parts = f.parts()) return advance_by_parts(*parts, f, t, h, x);
    switch (x.size()) {
      case 1:
        return advance<1>(f, t, h, x);
      case 2:
        return advance<2>(f, t, h, x);
      case 3:
        return advance<3>(f, t, h, x);
      case 4:
        return advance<4>(f, t, h, x);
      default:
        return advance<0>(f, t, h, x);
    }
  }

 private:
  // N states, or (N = 0) as many as x has. Not vectorised: the blocks store the stage
  // derivatives one double at a time, and loading them two at a time stalls on the stores.
  template <std::size_t N>
  BLOCKFLOW_NO_VECTORIZE double advance(OdeSystem& f, double t, double h, std::span<double> state) {
    const std::size_t n = N > 0 ? N : state.size();
    double* x = state.data();
    double* s = f.stage_state();
    if (s == nullptr) s = stage_.data();
    const double* k1 = k1_.data();
    const double* k2 = k2_.data();
    const double* k3 = k3_.data();
    const double* k4 = k4_.data();
    const double half = h / 2, sixth = h / 6;
    f.derivatives(t, x, k1_.data(), true);
    for (std::size_t i = 0; i < n; ++i) s[i] = x[i] + half * k1[i];
    f.derivatives(t + half, s, k2_.data(), false);
    for (std::size_t i = 0; i < n; ++i) s[i] = x[i] + half * k2[i];
    f.derivatives(t + half, s, k3_.data(), false);
    for (std::size_t i = 0; i < n; ++i) s[i] = x[i] + h * k3[i];
    f.derivatives(t + h, s, k4_.data(), false);
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = x[i] += sixth * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    stats_.evaluations += 4;
    stats_.accepted += 1;
    return h;
  }

  // The same step, part after part (see OdeSystemParts): each state's arithmetic is
  // advance's, so the numbers are too.
  BLOCKFLOW_NO_VECTORIZE double advance_by_parts(OdeSystemParts& parts, OdeSystem& f, double t,
                                                 double h, std::span<double> state) {
    double* x = state.data();
    double* s = f.stage_state();
    if (s == nullptr) s = stage_.data();
    double *k1 = k1_.data(), *k2 = k2_.data(), *k3 = k3_.data(), *k4 = k4_.data();
    const double half = h / 2, sixth = h / 6;
    for (int p = 0, count = parts.count(); p < count; ++p) {
      const std::span<const StateRange> ranges = parts.states(p);
      parts.derivatives(p, 0, t, x, k1, true);
      for_each_state(ranges, [&](std::size_t i) { s[i] = x[i] + half * k1[i]; });
      parts.derivatives(p, 1, t + half, s, k2, false);
      for_each_state(ranges, [&](std::size_t i) { s[i] = x[i] + half * k2[i]; });
      parts.derivatives(p, 2, t + half, s, k3, false);
      for_each_state(ranges, [&](std::size_t i) { s[i] = x[i] + h * k3[i]; });
      parts.derivatives(p, 3, t + h, s, k4, false);
      for_each_state(
          ranges, [&](std::size_t i) { x[i] += sixth * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]); });
    }
    std::copy(state.begin(), state.end(), s);  // as in heun's
    stats_.evaluations += 4;
    stats_.accepted += 1;
    return h;
  }

  std::vector<double> k1_, k2_, k3_, k4_, stage_;
};

// Dormand-Prince 5(4). The last stage is f(t + h, x1) (first same as last): the error
// estimate and the dense output use it.
struct Dopri5Tableau {
  static constexpr int kStages = 7;
  static constexpr int kOrder = 5;  // of the error estimate's step-size law
  static constexpr std::array<double, 7> c{0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  static constexpr std::array<std::array<double, 6>, 7> a{{
      {},
      {1.0 / 5},
      {3.0 / 40, 9.0 / 40},
      {44.0 / 45, -56.0 / 15, 32.0 / 9},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84},
  }};
  // x1 = x + h Σ b_i k_i with b the last row of a (b_7 = 0): first same as last.
  // The error estimate h Σ e_i k_i, e = b - b̂.
  static constexpr std::array<double, 7> e{
      71.0 / 57600, 0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
};

// Bogacki-Shampine 3(2), also first same as last.
struct Bs23Tableau {
  static constexpr int kStages = 4;
  static constexpr int kOrder = 3;
  static constexpr std::array<double, 4> c{0, 1.0 / 2, 3.0 / 4, 1};
  static constexpr std::array<std::array<double, 3>, 4> a{{
      {},
      {1.0 / 2},
      {0, 3.0 / 4},
      {2.0 / 9, 1.0 / 3, 4.0 / 9},
  }};
  // b is the last row of a (b_4 = 0).
  static constexpr std::array<double, 4> e{2.0 / 9 - 7.0 / 24, 1.0 / 3 - 1.0 / 4, 4.0 / 9 - 1.0 / 3,
                                           -1.0 / 8};
};

template <typename Tableau>
class EmbeddedRungeKutta final : public Solver {
 public:
  EmbeddedRungeKutta(std::string_view name, int n, const SolverSettings& settings)
      : name_(name), control_(settings, n, Tableau::kOrder), x0_(n), x1_(n), err_(n), stage_(n) {
    for (auto& k : k_) k.resize(n);
  }
  std::string_view name() const override { return name_; }
  bool error_controlled() const override { return true; }

  double step(OdeSystem& f, double t, double h_max, std::span<double> x) override {
    const Eigen::Index n = static_cast<Eigen::Index>(x.size());
    Map state(x.data(), n);
    f.derivatives(t, x.data(), k_[0].data(), true);
    ++stats_.evaluations;
    double h = control_.propose(h_max, [&] {
      auto eval = [&](double s, const double* y, double* dy) {
        f.derivatives(s, y, dy, false);
        ++stats_.evaluations;
      };
      return first_step(eval, t, x, k_[0], control_, Tableau::kOrder, h_max);
    });
    for (;;) {
      for (int s = 1; s < Tableau::kStages; ++s) {
        stage_ = state;
        for (int j = 0; j < s; ++j) {
          if (Tableau::a[s][j] != 0) stage_ += (h * Tableau::a[s][j]) * k_[j];
        }
        if (s == Tableau::kStages - 1) x1_ = stage_;  // the last stage is at x1 itself
        f.derivatives(t + Tableau::c[s] * h, stage_.data(), k_[s].data(), false);
        ++stats_.evaluations;
      }
      err_.setZero();
      for (int j = 0; j < Tableau::kStages; ++j) err_ += (h * Tableau::e[j]) * k_[j];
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

  void interpolate(double theta, std::span<double> out) const override;
  void restart() override { control_.restart(); }

 private:
  std::string_view name_;
  StepControl control_;
  std::array<Eigen::VectorXd, Tableau::kStages> k_;
  Eigen::VectorXd x0_, x1_, err_, stage_;
  double h_ = 0;  // the last accepted step, for the dense output
};

// Dormand and Prince's continuous extension of order 4 (Hairer, Nørsett and Wanner).
template <>
void EmbeddedRungeKutta<Dopri5Tableau>::interpolate(double theta, std::span<double> out) const {
  constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                   d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                   d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
  const double s = 1 - theta;
  for (Eigen::Index i = 0; i < x0_.size(); ++i) {
    const double dy = x1_[i] - x0_[i];
    const double r3 = h_ * k_[0][i] - dy;
    const double r4 = dy - h_ * k_[6][i] - r3;
    const double r5 = h_ * (d1 * k_[0][i] + d3 * k_[2][i] + d4 * k_[3][i] + d5 * k_[4][i] +
                            d6 * k_[5][i] + d7 * k_[6][i]);
    out[i] = x0_[i] + theta * (dy + s * (r3 + theta * (r4 + s * r5)));
  }
}

// Cubic Hermite interpolation on x0, x1, f0 = k1 and f1 = k4: third order, as the method.
template <>
void EmbeddedRungeKutta<Bs23Tableau>::interpolate(double theta, std::span<double> out) const {
  const double t2 = theta * theta, t3 = t2 * theta;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + theta, h01 = -2 * t3 + 3 * t2,
               h11 = t3 - t2;
  for (Eigen::Index i = 0; i < x0_.size(); ++i) {
    out[i] = h00 * x0_[i] + h10 * h_ * k_[0][i] + h01 * x1_[i] + h11 * h_ * k_[3][i];
  }
}

}  // namespace

std::unique_ptr<Solver> make_runge_kutta(std::string_view name, int n,
                                         const SolverSettings& settings) {
  if (name == "euler") return std::make_unique<Euler>(n);
  if (name == "heun") return std::make_unique<Heun>(n);
  if (name == "rk4") return std::make_unique<Rk4>(n);
  if (name == "dopri5") {
    return std::make_unique<EmbeddedRungeKutta<Dopri5Tableau>>("dopri5", n, settings);
  }
  if (name == "bs23") return std::make_unique<EmbeddedRungeKutta<Bs23Tableau>>("bs23", n, settings);
  return nullptr;
}

}  // namespace blockflow::detail
