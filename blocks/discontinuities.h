// Discontinuous (nonlinear) blocks, as Simulink's of the same names; all inherit their sample
// time from their inputs, work element-wise on vectors (a scalar parameter expands), and
// switch exactly: each declares crossing functions and keeps its branch in modes(), held
// while hold_mode() is true (the stages of an error-controlled solver), so that the solver
// integrates a smooth function and the engine ends the step where the branch changes.
//   DeadZone                y = 0 in [lower, upper], u - upper above, u - lower below
//   Relay                   on at u >= on_threshold, off at u <= off_threshold, else as it was
//   Quantizer               y = interval * round(u / interval)  (half away from zero)
//   CoulombViscousFriction  y = sign(u) * (coulomb + viscous * |u|)
//   MinMax                  the min or max over its inputs, or over one input's elements
// Each class's spec sheet (its `blockflow blocks` page) is its static type(), next to it in
// discontinuities.cpp. Abs and Sign are in arithmetic.h.
#pragma once

#include <string>

#include "blockflow/registry.h"

namespace blockflow::blocks {

class DeadZone final : public Block {
 public:
  // <block type="DeadZone" name="dz" lower="-0.5" upper="0.5"/>
  DeadZone(Eigen::VectorXd lower, Eigen::VectorXd upper);
  static BlockType type();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  Eigen::VectorXd lower_, upper_;
};

class Relay final : public Block {
 public:
  // <block type="Relay" name="heater" on_threshold="-19" off_threshold="-21" initial="on"/>
  Relay(Eigen::VectorXd on_threshold, Eigen::VectorXd off_threshold, Eigen::VectorXd on_value,
        Eigen::VectorXd off_value, const std::string& initial);
  static BlockType type();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  // Whether element i is on, from its input and the mode of the last major step.
  bool is_on(int i, double u, double mode) const;
  Eigen::VectorXd on_threshold_, off_threshold_, on_value_, off_value_;
  bool initial_on_;
};

class Quantizer final : public Block {
 public:
  // <block type="Quantizer" name="q" interval="0.5"/>
  explicit Quantizer(double interval);
  static BlockType type();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  double interval_;
};

class CoulombViscousFriction final : public Block {
 public:
  // <block type="CoulombViscousFriction" name="f" coulomb="0.3" viscous="0.02"/>
  CoulombViscousFriction(Eigen::VectorXd coulomb, Eigen::VectorXd viscous);
  static BlockType type();
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  Eigen::VectorXd coulomb_, viscous_;
};

class MinMax final : public Block {
 public:
  // <block type="MinMax" name="m" function="max" inputs="2"/>
  MinMax(const std::string& function, double inputs);
  static BlockType type();
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  // The candidates of output element i: input j's element i (scalars expanded), or with one
  // input, its element j.
  double candidate(const Context& c, int j, int i) const;
  int candidates(const Context& c) const;
  bool max_;
  int inputs_;
};

void register_discontinuity_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
