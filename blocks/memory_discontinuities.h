// Discontinuities that remember the last major step, as Simulink's of the same names: their
// output follows from the input now and their output then, kept in the discrete state and
// updated after every major step (Configuration::set_updated_at_major_steps), so they work
// at the continuous rate as at a discrete one. Element-wise on vectors, a scalar parameter
// expanding; the branch each took at the last major step is held in modes() through a step.
//   RateLimiter  y = u, unless (u - y_k) / (t - t_k) is above rising or below falling: then
//                y = y_k + rising (t - t_k), or y_k + falling (t - t_k); y = u at the first
//   Backlash     y = y_k while |u - y_k| <= width/2 (disengaged); pushed, y = u -+ width/2
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

// Discrete state [taken, t_k, y_k...]; modes per element: 0 before the first step, then one
// of its branches (memory_discontinuities.cpp).
class RateLimiter final : public Block {
 public:
  // <block type="RateLimiter" name="slew" rising="2" falling="-0.5"/>
  RateLimiter(Eigen::VectorXd rising, Eigen::VectorXd falling);
  static BlockType type();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  Eigen::VectorXd rising_, falling_;
};

// Discrete state [taken, y_k...]; modes per element as RateLimiter's.
class Backlash final : public Block {
 public:
  // <block type="Backlash" name="gear" width="0.2" initial="0"/>
  Backlash(Eigen::VectorXd width, Eigen::VectorXd initial);
  static BlockType type();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  Eigen::VectorXd width_, initial_;
};

void register_memory_discontinuity_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
