// Hand-written twins of the paper's two diagrams: the same mathematics in plain C++, with
// no engine, to check the engine against (tests) and to time it against (benchmarks).
#pragma once

#include <vector>

namespace blockflow::twins {

struct Experiment {
  // Servo and LuGre friction (paper section 4).
  double J = 0.01, sigma0 = 260, sigma1 = 2.5, sigma2 = 0.02, Fc = 0.28, Fs = 0.34, vs = 0.01;
  // Reference yd = sin(2 pi f t), control period, plant step, duration.
  double frequency = 0.25, Ts = 1e-3, h = 1e-4, stop = 20;
  // Initial (or fixed) PID gains, and the tuner's rates.
  double kp = 2, ki = 0.002, kd = 300;
  double eta_p = 3e4, eta_i = 3, eta_d = 1e3;
  // The RBF identifier.
  int neurons = 6;
  double center0 = 10, width0 = 20, weight0 = 1, eta = 0.25, alpha = 0.5;
};

// One control sample k (t = k·Ts), under the names the diagrams log.
struct Sample {
  double t, yd, y, e, u;
  double kp, ki, kd, jacobian, ym;  // the fixed PID leaves its gains here, jacobian = ym = 0
};

// pid_lugre.xml: the fixed-gain incremental PID.
std::vector<Sample> fixed_pid(const Experiment& x);
// The same, its plant's signals passed through memory as the engine passes them (see
// paper_twins.cpp): about what the engine would cost if its calls and bookkeeping were free.
std::vector<Sample> fixed_pid_through_memory(const Experiment& x);
// rbf_pid_lugre.xml: the RBF-tuned PID of Figure 1.
std::vector<Sample> rbf_pid(const Experiment& x);

}  // namespace blockflow::twins
