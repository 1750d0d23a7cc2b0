// The paper's adaptive controller (equations (5)-(23)): an RBF network that identifies
// the plant online and gives its Jacobian, and an incremental PID whose gains follow it.
//
//   RBFIdentifier  m Gaussian units over the input vector X(k) (width n, from its
//                  connection), one learning step per hit:
//     forward  h_j = exp(-|X - c_j|² / (2 b_j²))                          (15)
//              ym = Σ w_j h_j    (with the weights before the update)     (16)
//     weights  w_j(k) = w_j(k-1) + η·err·h_j + α·(w_j(k-1) - w_j(k-2))   (18)
//     widths   b_j(k) = b_j(k-1) + η·err·w_j(k)·h_j·|X - c_j|²/b_j(k-1)³
//                       + α·(b_j(k-1) - b_j(k-2))                        (19, 20)
//     centres  c_ij(k) = c_ij(k-1) + η·err·w_j(k)·h_j·(x_i - c_ij)/b_j(k)²
//                        + α·(c_ij(k-1) - c_ij(k-2))                     (21, 22)
//              (with the factor h_j of the true gradient, which the paper's (21) omits)
//     jacobian ∂ym/∂x_1 = Σ w_j(k)·h_j·(c_1j(k) - x_1)/b_j(k)²          (23)
//                  where err = y(k) - ym. Inputs x (X(k)) and y (y(k)), both direct
//                  feedthrough; outputs ym and jacobian.
//
//   PIDTuner       incremental PID, gains by gradient descent on E = e²/2:
//     x(k) = [e(k)-e(k-1), e(k), e(k)-2e(k-1)+e(k-2)]                    (6-8)
//     kp += eta_p·e(k)·jacobian·x1(k-1), likewise ki (x2), kd (x3)       (12-14)
//           (x(k-1), the regressor that produced du(k-1), on which y(k) depends)
//     gains clamped at >= 0 when clamp = 1
//     du(k) = kp·x1 + ki·x2 + kd·x3                                      (10)
//     u(k) = u(k-1) + du(k), limited to [umin, umax] if given            (9)
//                  Inputs e and jacobian (direct feedthrough); outputs u, du (the
//                  increment applied), kp, ki, kd (after this step's update).
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

struct RBFParameters {
  int neurons = 6;
  Eigen::VectorXd center0;  // 1, m or m·n values (neuron-major)
  Eigen::VectorXd width0;   // 1 or m values, > 0
  Eigen::VectorXd weight0;  // 1 or m values
  double eta = 0.25;
  double alpha = 0.5;
};

class RBFIdentifier final : public Block {
 public:
  // <block type="RBFIdentifier" name="id" sample_time="Ts" neurons="6" center0="10"
  //        width0="20" weight0="1" eta="0.25" alpha="0.5"/>
  RBFIdentifier(SampleTime sample_time, RBFParameters p);
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  void output(Context& c) const override;
  void update(Context& c) const override;

  // Discrete state, in order: w(k-1), w(k-2), b(k-1), b(k-2) (m each), c(k-1), c(k-2)
  // (m·n each, neuron-major). Scratch: w, b, c at k, then h and |X - c|² (m each).

 private:
  struct State {
    double *w1, *w2, *b1, *b2, *c1, *c2;  // at k-1 and k-2: the discrete state
    double *w_next, *b_next, *c_next;     // at k, from output(), for update(): scratch
    double *h, *distance2;                // the forward pass: scratch
  };
  State state(const Context& c) const;

  RBFParameters p_;
  int n_ = 0;  // input width, known after configure
};

struct PIDTunerParameters {
  double kp0 = 0, ki0 = 0, kd0 = 0;
  double eta_p = 0, eta_i = 0, eta_d = 0;
  bool clamp = true;
  double umin = -1e300, umax = 1e300;
};

class PIDTuner final : public Block {
 public:
  // <block type="PIDTuner" name="pid" sample_time="Ts" kp0="2" ki0="0.002" kd0="300"
  //        eta_p="3e4" eta_i="3" eta_d="1e3"/>
  PIDTuner(SampleTime sample_time, const PIDTunerParameters& p);
  void configure(Configuration& config) override { config.set_discrete_state_size(kStateSize); }
  void initialize(InitialContext& c) const override;
  void output(Context& c) const override;
  void update(Context& c) const override;

  // Discrete state: e(k-1), e(k-2), u(k-1), x(k-1) (3), kp, ki, kd.
  static constexpr int kStateSize = 9;

 private:
  struct Step {
    double x[3];
    double kp, ki, kd, du, u;
  };
  Step step(const Context& c) const;

  PIDTunerParameters p_;
};

void register_adaptive_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
