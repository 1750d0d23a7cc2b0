// Continuous delays, as Simulink's of the same names: the input's history kept at the major
// steps (in the discrete state, updated after each: Configuration::set_updated_at_major_steps)
// and interpolated by a cubic through the four samples around the time asked for.
//   TransportDelay          y(t) = u(t - delay), initial while t - delay < t0
//   VariableTransportDelay  y(t) = u(t - d(t)), d the second input, in [0, maximum_delay]
// A delay is no direct feedthrough from u (it breaks loops); between the last major step and
// now (a delay shorter than the step) the cubic extrapolates the last samples.
//
// TransportDelay locates where its output cannot be smooth: at t0 + delay it jumps from
// `initial` to u(t0), and the loop it sits in passes that on as kinks at t0 + 2 delay and
// t0 + 3 delay (the breakpoints of a delay equation); each is a zero crossing, so an
// error-controlled solver takes a major step there, and no cubic spans one.
//
// An input that jumps between two major steps (a discrete controller's output, a Step) is
// delayed as the samples around the jump interpolated: delay a discrete signal at its own
// rate (TappedDelay, UnitDelay) instead.
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

// The samples (t, u(t)) of the last major steps, oldest first, in a ring of `capacity` in a
// block's discrete state: [held, oldest, first time, next breakpoint, times..., values...].
class History {
 public:
  History(int capacity, int width) : capacity_(capacity), width_(width) {}
  static constexpr int kHeader = 4;
  int state_size() const { return kHeader + capacity_ * (1 + width_); }
  int capacity() const { return capacity_; }

  // The first time recorded (the run's start), and whether any is.
  template <typename State>
  static bool empty(const State& s) {
    return s[0] == 0;
  }
  template <typename State>
  static double start(const State& s) {
    return s[2];
  }

  // Adds u at time t. Throws if the buffer is full and its oldest samples are still needed
  // for the times from `earliest_needed` on.
  void record(Context::Vector s, double t, const Context::ConstVector& u,
              double earliest_needed) const;
  // u at time `at`, from the samples in [from, to) only (a smooth stretch): interpolated, or
  // extrapolated past the newest one. Needs a sample.
  void value_at(const Context::ConstVector& s, double at, double from, double to,
                Context::Vector y) const;
  // Whether a sample was taken at time t (or just past it).
  bool landed_at(const Context::ConstVector& s, double t) const;

 private:
  int held(const Context::ConstVector& s) const { return static_cast<int>(s[0]); }
  // The j-th oldest sample's place in the ring.
  int slot(const Context::ConstVector& s, int j) const {
    return (static_cast<int>(s[1]) + j) % capacity_;
  }
  double time(const Context::ConstVector& s, int j) const { return s[kHeader + slot(s, j)]; }
  double value(const Context::ConstVector& s, int j, int i) const {
    return s[kHeader + capacity_ + slot(s, j) * width_ + i];
  }
  // The number of samples older than t (those at or after it: from there on).
  int older_than(const Context::ConstVector& s, double t) const;

  int capacity_;
  int width_;
};

class TransportDelay final : public Block {
 public:
  // <block type="TransportDelay" name="dead_time" delay="2" initial="0" buffer="4096"/>
  TransportDelay(double delay, Eigen::VectorXd initial, int buffer);
  static BlockType type();
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

  // The breakpoints located after t0: t0 + k delay for k = 1, ..., kBreakpoints.
  static constexpr int kBreakpoints = 3;

 private:
  double delay_;
  Eigen::VectorXd initial_;
  int buffer_;
  History history_{0, 0};  // sized by configure()
};

class VariableTransportDelay final : public Block {
 public:
  // <block type="VariableTransportDelay" name="d" maximum_delay="5" initial="0"/>
  VariableTransportDelay(double maximum_delay, Eigen::VectorXd initial, int buffer);
  static BlockType type();
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  double maximum_delay_;
  Eigen::VectorXd initial_;
  int buffer_;
  History history_{0, 0};
};

void register_transport_delay_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
