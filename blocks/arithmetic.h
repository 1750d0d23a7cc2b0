// Memoryless arithmetic; all inherit their sample time from their inputs.
//   Gain        y = k .* u (scalar or vector k), or y = K * u (K written with rows: "1, 2; 3, 4")
//   Sum         y = s1*u1 + s2*u2 + ...  signs="+-+"; one sign: y = +/- sum of u's elements
//   Product     y = u1 * u2 / u3 ...     ops="**/";  one op: the product of u's elements
//   Saturation  y = min(max(u, lower), upper)       zero crossings at both limits
//   Abs, Sign   y = |u|, y = sign(u)                zero crossing at u = 0
// Element-wise on vectors; a scalar input expands against vector ones.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "blockflow/registry.h"

namespace blockflow::blocks {

class Gain final : public Block {
 public:
  // <block type="Gain" name="k" gain="1/tau"/>
  Gain(Eigen::MatrixXd gain, bool matrix);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override {
    // Scalar in, scalar out: the common case, without the general path's stack frame.
    if (scalar_io_) {
      c.output_value(0) = scalar_ * c.input_value(0);
    } else {
      general_output(c);
    }
  }
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;

 private:
  void general_output(Context& c) const;
  // What output() reads first, the rest on the heap: in a diagram of 100 000 gains, each
  // takes 48 bytes of the arena a run streams through (40 and its header).
  double scalar_;  // the gain when it is one number
  bool matrix_;
  bool scalar_io_ = false;                       // set by configure()
  std::unique_ptr<const Eigen::MatrixXd> gain_;  // a matrix or vector gain; null for a number
};

class Sum final : public Block {
 public:
  // <block type="Sum" name="e" signs="+-"/>
  explicit Sum(const std::string& signs);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override {
    if (scalar_inputs_ == 2) {
      // e = r - y, the common case, bit for bit as the general loop adds (0 + s0·u0 + s1·u1),
      // each ±1 product taken as an add or a subtract: on the path from the second input
      // (a plant's friction, say) one operation instead of two.
      const double first = c.input_value(0), second = c.input_value(1);
      const double v = first_signs_[0] > 0 ? 0.0 + first : 0.0 - first;
      c.output_value(0) = first_signs_[1] > 0 ? v + second : v - second;
    } else {
      general_output(c);
    }
  }
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;

 private:
  void general_output(Context& c) const;
  // Inline (the scalar case reads only these), and small: with its header a Sum fills 64
  // bytes of the arena.
  std::array<std::int8_t, 4> first_signs_{};
  std::int8_t scalar_inputs_ = 0;  // set by configure(): 2 for two scalar inputs
  std::vector<double> signs_;
};

class Product final : public Block {
 public:
  // <block type="Product" name="p" ops="**/"/>
  explicit Product(const std::string& ops);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;

 private:
  std::vector<bool> divide_;
};

class Saturation final : public Block {
 public:
  // <block type="Saturation" name="limit" lower="-1" upper="1"/>
  Saturation(Eigen::VectorXd lower, Eigen::VectorXd upper);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  Eigen::VectorXd lower_, upper_;
};

class AbsOrSign final : public Block {
 public:
  // <block type="Abs" name="a"/>, <block type="Sign" name="s"/>
  explicit AbsOrSign(bool sign);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  bool sign_;
};

void register_arithmetic_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
