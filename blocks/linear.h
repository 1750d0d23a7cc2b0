// Linear systems, continuous and discrete (issue #21):
//   TransferFunction          H(s) = num(s)/den(s), descending powers of s, proper
//   ZeroPoleGain              H(s) = k (s - z1)...(s - zm) / ((s - p1)...(s - pn))
//   StateSpace                x' = Ax + Bu,            y = Cx + Du
//   DiscreteTransferFunction  H(z) = num(z)/den(z), descending powers of z, proper
//   DiscreteStateSpace        x(k+1) = Ax(k) + Bu(k),  y(k) = Cx(k) + Du(k)
//   DiscreteFIR               y(k) = b0 u(k) + b1 u(k-1) + ..., channel by channel
// The transfer functions are realised in controllable canonical form (as MATLAB's tf2ss),
// and every block but the FIR runs that realisation, a LinearModel: continuous in a
// LinearSystem, discrete in a DiscreteLinearSystem.
#pragma once

#include <string>

#include "blockflow/registry.h"

namespace blockflow {
class ExpressionScope;
}

namespace blockflow::blocks {

// A state-space model and its initial state: n states, m inputs, p outputs.
struct LinearModel {
  Eigen::MatrixXd A, B, C, D;  // n x n, n x m, p x n, p x m
  Eigen::VectorXd initial;     // n
  // A SISO transfer function's controllable canonical form: A's first row is -a, its
  // subdiagonal ones, B = e1, C = c^T, D = d. Run by loops over a and c alone.
  bool companion = false;
  Eigen::VectorXd a, c;  // the monic denominator's a1..an; C's row
  double d = 0;
  bool direct = false;  // feedthrough(), kept: output() reads u only then

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
  // Whether y depends on u at the same instant: D has a nonzero entry.
  bool feedthrough() const { return (D.array() != 0).any(); }

  // y = Cx + Du. No allocation.
  void output(const double* x, const double* u, double* y) const;
  // next = Ax + Bu (the derivative, or the next discrete state); `next` is not `x`.
  void advance(const double* x, const double* u, double* next) const;
};

// The controllable canonical realisation of numerator/denominator (descending powers),
// normalised by the denominator's leading coefficient, from a zero state. Throws
// BlockError for an empty, improper or zero-leading polynomial.
LinearModel transfer_function_model(Eigen::VectorXd numerator, const Eigen::VectorXd& denominator);

// (A, B, C, D, initial) checked against each other: BlockError naming the parameter and the
// size it must have. D = 0 (1x1) stands for a p x m zero matrix; one initial value for all.
LinearModel state_space_model(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                              Eigen::MatrixXd D, const Eigen::VectorXd& initial);

// The coefficients, in descending powers, of (x - r1)(x - r2)... over the roots written in
// `roots` ("-1, -2+3i, -2-3i": real numbers, a+bi, bi; j for i; commas or spaces between).
// Complex roots must come in conjugate pairs: BlockError naming `parameter` otherwise.
// `scope`: where a real root written with parameters ("-wn") is evaluated; none: numbers only.
Eigen::VectorXd polynomial_from_roots(const std::string& roots, const std::string& parameter,
                                      const ExpressionScope* scope = nullptr);

// TransferFunction, ZeroPoleGain, StateSpace: x' = Ax + Bu, y = Cx + Du.
class LinearSystem final : public Block {
 public:
  // <block type="TransferFunction" name="plant" numerator="1" denominator="1, 0.4, 4"/>
  explicit LinearSystem(LinearModel model);
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  void output(Context& c) const override;
  void derivatives(Context& c) const override;
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;
  const LinearModel& model() const { return model_; }

 private:
  LinearModel model_;
};

// DiscreteTransferFunction, DiscreteStateSpace: x(k+1) = Ax(k) + Bu(k), y(k) = Cx(k) + Du(k).
// A general model's discrete state is 2n long: x, then where update() builds x(k+1).
class DiscreteLinearSystem final : public Block {
 public:
  // <block type="DiscreteStateSpace" name="c" A="0.9" B="1" C="0.1" sample_time="0.01"/>
  DiscreteLinearSystem(LinearModel model, SampleTime sample_time);
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  const LinearModel& model() const { return model_; }

 private:
  LinearModel model_;
};

// y(k) = sum_i b_i u(k - i) on each element of u; u(k - i) = 0 before the first hit.
class DiscreteFIR final : public Block {
 public:
  // <block type="DiscreteFIR" name="avg" coefficients="0.5, 0.5" sample_time="0.01"/>
  DiscreteFIR(Eigen::VectorXd coefficients, SampleTime sample_time);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;

 private:
  Eigen::VectorXd b_;  // b0, b1, ...
};

void register_linear_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
