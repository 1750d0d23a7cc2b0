#include "paper_twins.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace blockflow::twins {
namespace {

// theta, omega and the bristle deflection z.
struct Plant {
  double theta = 0, omega = 0, z = 0;
};

struct Rates {
  double theta, omega, z;
};

struct Friction {
  double force, zdot;
};

// LuGre, eqs. (2)-(4).
Friction lugre(const Experiment& x, double v, double z) {
  const double s = (v / x.vs) * (v / x.vs);
  // exp(-s) underflows to exactly 0 past 746; skip libm's slow underflow path there.
  const double stribeck = x.Fc + (x.Fs - x.Fc) * (s > 746 ? 0.0 : std::exp(-s));
  const double zdot = v - x.sigma0 * std::abs(v) * z / stribeck;
  return {x.sigma0 * z + x.sigma1 * zdot + x.sigma2 * v, zdot};
}

Rates plant_rates(const Experiment& x, const Plant& p, double u) {
  const Friction f = lugre(x, p.omega, p.z);
  return {p.omega, (u - f.force) / x.J, f.zdot};
}

// The same rates with the plant's signals passed through memory as the engine passes them
// from block to block: the stage state (which the inertia's outputs are read from in
// place), the friction and its dz/dt, the torque and the derivatives are each stored and
// loaded again (the barrier keeps the compiler from holding them in registers), in the
// engine's order. No calls, no dispatch, no Context: what is left is what passing the
// signals through memory costs on the chain of dependent operations.
struct Wires {
  double stage[3];
  double friction, zdot, torque;
  double rate[3];
};

inline void barrier() {
  asm volatile("" ::: "memory");
}

Rates plant_rates_through_memory(const Experiment& x, Wires& w, const Plant& p, double u) {
  w.stage[0] = p.theta;  // the solver's stage state
  w.stage[1] = p.omega;
  w.stage[2] = p.z;
  barrier();
  const Friction f = lugre(x, w.stage[1], w.stage[2]);  // LuGreFriction's output
  w.friction = f.force;
  w.zdot = f.zdot;
  barrier();
  w.torque = u - w.friction;  // Sum
  barrier();
  w.rate[0] = w.stage[1];  // the derivatives
  w.rate[1] = w.torque / x.J;
  w.rate[2] = w.zdot;
  barrier();
  return {w.rate[0], w.rate[1], w.rate[2]};
}

// Classical RK4 over one control period with u held, in steps of x.h.
template <typename PlantRates>
void advance(const Experiment& x, Plant& p, double u, PlantRates rates) {
  const int steps = static_cast<int>(std::lround(x.Ts / x.h));
  const double h = x.h;
  for (int i = 0; i < steps; ++i) {
    const Rates k1 = rates(p, u);
    const Rates k2 =
        rates({p.theta + h / 2 * k1.theta, p.omega + h / 2 * k1.omega, p.z + h / 2 * k1.z}, u);
    const Rates k3 =
        rates({p.theta + h / 2 * k2.theta, p.omega + h / 2 * k2.omega, p.z + h / 2 * k2.z}, u);
    const Rates k4 = rates({p.theta + h * k3.theta, p.omega + h * k3.omega, p.z + h * k3.z}, u);
    p.theta += h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
    p.omega += h / 6 * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
    p.z += h / 6 * (k1.z + 2 * k2.z + 2 * k3.z + k4.z);
  }
}

void advance(const Experiment& x, Plant& p, double u) {
  advance(x, p, u, [&](const Plant& s, double v) { return plant_rates(x, s, v); });
}

int sample_count(const Experiment& x) {
  return static_cast<int>(std::lround(x.stop / x.Ts)) + 1;
}

double reference(const Experiment& x, double t) {
  return std::sin(2 * M_PI * x.frequency * t);
}

template <typename AdvancePlant>
std::vector<Sample> fixed_pid_with(const Experiment& x, AdvancePlant advance_plant) {
  std::vector<Sample> out;
  out.reserve(sample_count(x));
  Plant plant;
  double e1 = 0, e2 = 0, u1 = 0;
  for (int k = 0; k < sample_count(x); ++k) {
    const double t = k * x.Ts;
    const double yd = reference(x, t);
    const double y = plant.theta;
    const double e = yd - y;
    const double du = x.kp * (e - e1) + x.ki * e + x.kd * (e - 2 * e1 + e2);
    const double u = u1 + du;
    out.push_back({t, yd, y, e, u, x.kp, x.ki, x.kd, 0, 0});
    e2 = e1;
    e1 = e;
    u1 = u;
    if (k + 1 < sample_count(x)) advance_plant(plant, u);
  }
  return out;
}

}  // namespace

std::vector<Sample> fixed_pid(const Experiment& x) {
  return fixed_pid_with(x, [&](Plant& p, double u) { advance(x, p, u); });
}

std::vector<Sample> fixed_pid_through_memory(const Experiment& x) {
  Wires wires{};
  return fixed_pid_with(x, [&](Plant& p, double u) {
    advance(x, p, u,
            [&](const Plant& s, double v) { return plant_rates_through_memory(x, wires, s, v); });
  });
}

std::vector<Sample> rbf_pid(const Experiment& x) {
  std::vector<Sample> out;
  out.reserve(sample_count(x));
  constexpr int n = 3;  // X = [du(k-1), y(k-1), y(k-2)]
  const int m = x.neurons;
  using Centre = std::array<double, n>;
  // Network parameters at k-1 and k-2; c[j][i] is centre i of neuron j.
  std::vector<double> w(m, x.weight0), w_old = w, b(m, x.width0), b_old = b;
  std::vector<Centre> c(m, Centre{x.center0, x.center0, x.center0}), c_old = c;
  std::vector<double> h(m), d2(m);
  double kp = x.kp, ki = x.ki, kd = x.kd;
  double e1 = 0, e2 = 0, u1 = 0, du1 = 0, y1 = 0, y2 = 0;
  double regressor[3] = {0, 0, 0};  // x(k-1) of the PID
  Plant plant;
  for (int k = 0; k < sample_count(x); ++k) {
    const double t = k * x.Ts;
    const double yd = reference(x, t);
    const double y = plant.theta;
    const double e = yd - y;

    // Identifier on X = [du(k-1), y(k-1), y(k-2)].
    const double X[3] = {du1, y1, y2};
    double ym = 0;
    for (int j = 0; j < m; ++j) {
      d2[j] = 0;
      for (int i = 0; i < n; ++i) d2[j] += (X[i] - c[j][i]) * (X[i] - c[j][i]);
      h[j] = std::exp(-d2[j] / (2 * b[j] * b[j]));
      ym += w[j] * h[j];
    }
    const double err = y - ym;
    double jacobian = 0;
    for (int j = 0; j < m; ++j) {
      const double w_new = w[j] + x.eta * err * h[j] + x.alpha * (w[j] - w_old[j]);
      const double b_new = b[j] + x.eta * err * w_new * h[j] * d2[j] / (b[j] * b[j] * b[j]) +
                           x.alpha * (b[j] - b_old[j]);
      Centre c_new;
      for (int i = 0; i < n; ++i) {
        c_new[i] = c[j][i] + x.eta * err * w_new * h[j] * (X[i] - c[j][i]) / (b_new * b_new) +
                   x.alpha * (c[j][i] - c_old[j][i]);
      }
      jacobian += w_new * h[j] * (c_new[0] - X[0]) / (b_new * b_new);
      w_old[j] = w[j];
      w[j] = w_new;
      b_old[j] = b[j];
      b[j] = b_new;
      c_old[j] = c[j];
      c[j] = c_new;
    }

    // Tuned PID.
    const double xk[3] = {e - e1, e, e - 2 * e1 + e2};
    kp = std::max(0.0, kp + x.eta_p * e * jacobian * regressor[0]);
    ki = std::max(0.0, ki + x.eta_i * e * jacobian * regressor[1]);
    kd = std::max(0.0, kd + x.eta_d * e * jacobian * regressor[2]);
    const double du = kp * xk[0] + ki * xk[1] + kd * xk[2];
    const double u = u1 + du;
    out.push_back({t, yd, y, e, u, kp, ki, kd, jacobian, ym});

    std::copy(xk, xk + 3, regressor);
    e2 = e1;
    e1 = e;
    u1 = u;
    du1 = du;
    y2 = y1;
    y1 = y;
    if (k + 1 < sample_count(x)) advance(x, plant, u);
  }
  return out;
}

}  // namespace blockflow::twins
