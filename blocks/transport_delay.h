// Continuous delays, as Simulink's of the same names: the input's history kept at the major
// steps (in the discrete state, updated after each: Configuration::set_updated_at_major_steps)
// and interpolated by a cubic through the four samples around the time asked for.
//   TransportDelay          y(t) = u(t - delay), initial while t - delay < t0
//   VariableTransportDelay  y(t) = u(t - d(t)), d the second input, in [0, maximum_delay]
// A delay is no direct feedthrough from u (it breaks loops). Between the last major step and
// now (a delay shorter than the step) a straight line through the last two samples goes on:
// a cubic's extrapolation, fed back under a fixed step, is unstable.
//
// Each integrates its input as continuous states of its own (no output): an error-controlled
// solver's steps then resolve the input the history keeps, as they resolve any state, and not
// only what the delay's output drives.
//
// Where the input jumps, no cubic spans the jump: the history keeps marks, times where the
// input is discontinuous, and interpolates between two marks only. A mark is made at the
// start t0 (before it, the output is `initial`) and at a major step just past a located zero
// crossing where the input jumped with it (a Step, a Relay, the delay's own output in a
// loop). TransportDelay locates where its output passes each mark, at mark + delay, as a
// zero crossing, so an error-controlled solver steps there; in a loop that passage comes back
// into the input as a kink, which it marks in turn (two generations: t0 + delay and
// t0 + 2 delay after the start, the breakpoints of a delay equation). VariableTransportDelay
// locates where t - d reaches the next mark.
#pragma once

#include "blockflow/registry.h"

namespace blockflow::blocks {

// The samples (t, u(t)) of the last major steps, oldest first, in a ring of `capacity`, and
// the marks, in a block's discrete state:
//   [held, oldest, t0, marks held, (mark time, generation) x kMarks, times..., values...,
//    the input's integral at the newest sample...]
class History {
 public:
  static constexpr int kHeader = 4;
  static constexpr int kMarks = 16;
  History(int capacity, int width) : capacity_(capacity), width_(width) {}
  int state_size() const { return kHeader + 2 * kMarks + capacity_ * (1 + width_) + width_; }

  // Whether any sample is held, and the first one's time (the run's start).
  template <typename State>
  static bool empty(const State& s) {
    return s[0] == 0;
  }
  template <typename State>
  static double start(const State& s) {
    return s[2];
  }
  template <typename State>
  static int marks(const State& s) {
    return static_cast<int>(s[3]);
  }
  template <typename State>
  static double mark_time(const State& s, int i) {
    return s[kHeader + 2 * i];
  }
  // 0: a jump (the start, a switch); k > 0: a kink, a jump's k-th passage through the loop.
  template <typename State>
  static int mark_generation(const State& s, int i) {
    return static_cast<int>(s[kHeader + 2 * i + 1]);
  }

  // Adds u at time t. Throws if the buffer is full and its oldest samples are still needed
  // for the times from `earliest_needed` on.
  // `integral` is the input's integral from the start (the block's continuous state).
  void record(Context::Vector s, double t, const Context::ConstVector& u,
              const Context::ConstVector& integral, double earliest_needed) const;
  // Marks time t (the newest sample's) as a possible jump; with kMarks held, the oldest goes.
  static void mark(Context::Vector s, double t, int generation);
  // The stretch between two marks that time `at` lies in, [from, to): where it holds two
  // samples or more; else between two jumps (a kink's stretch too short to fit a line in).
  std::pair<double, double> stretch(const Context::ConstVector& s, double at) const;
  // The samples of the stretch [from, to) (and to's, at a kink): [first, end).
  std::pair<int, int> samples_in(const Context::ConstVector& s, double from, double to) const;
  // The last mark before t (-infinity: none).
  static double mark_before(const Context::ConstVector& s, double t);
  // The newest sample's time: the last major step's. Needs a sample.
  double newest(const Context::ConstVector& s) const { return time(s, held(s) - 1); }
  // u at time `at`, from the samples in [from, to) only: interpolated, or extrapolated past
  // the newest one. Needs a sample.
  void value_at(const Context::ConstVector& s, double at, double from, double to,
                Context::Vector y) const;
  // Whether u, about to be recorded at time t, jumped since the newest sample: whether the
  // input's integral over the step, exact, is far from the trapezoid of its two ends (a
  // smooth input's is within h^3 |u''| / 12; one that jumped at the step's end, h |du| / 2
  // off).
  bool jumped(const Context::ConstVector& s, const Context::ConstVector& u,
              const Context::ConstVector& integral, double t) const;

 private:
  int held(const Context::ConstVector& s) const { return static_cast<int>(s[0]); }
  int slot(const Context::ConstVector& s, int j) const {
    return (static_cast<int>(s[1]) + j) % capacity_;
  }
  int first_sample() const { return kHeader + 2 * kMarks; }
  int integral_at() const { return first_sample() + capacity_ * (1 + width_); }
  double time(const Context::ConstVector& s, int j) const { return s[first_sample() + slot(s, j)]; }
  double value(const Context::ConstVector& s, int j, int i) const {
    return s[first_sample() + capacity_ + slot(s, j) * width_ + i];
  }
  // The number of samples older than t (the index of the first at or after it).
  int older_than(const Context::ConstVector& s, double t) const;

  int capacity_;
  int width_;
};

// What both delays share: the input u (input 0, no direct feedthrough), its history, its
// integral as continuous states, and the output `initial` before the history reaches back.
class HistoryDelay : public Block {
 public:
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void derivatives(Context& c) const override { c.derivatives() = c.input(0); }

 protected:
  // Throws BlockError for a bad `initial` or buffer.
  HistoryDelay(Eigen::VectorXd initial, int buffer);
  // Checks `initial` against u, sizes the history and declares the states.
  void configure_history(Configuration& config);
  void give_initial(Context& c) const;
  History history_{0, 0};  // sized by configure_history()

 private:
  Eigen::VectorXd initial_;
  int buffer_;
};

class TransportDelay final : public HistoryDelay {
 public:
  // A jump's passage through y, in a loop, comes back as a kink: marked up to this
  // generation (t0 + delay and t0 + 2 delay from the start), and located.
  static constexpr int kGenerations = 3;

  // <block type="TransportDelay" name="dead_time" delay="2" initial="0"/>
  TransportDelay(double delay, Eigen::VectorXd initial, int buffer);
  static BlockType type();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  // The next time the output passes a mark, after the last major step (infinite: none).
  double next_passage(const Context::ConstVector& s) const;
  double delay_;
};

class VariableTransportDelay final : public HistoryDelay {
 public:
  // <block type="VariableTransportDelay" name="d" maximum_delay="5" initial="0"/>
  VariableTransportDelay(double maximum_delay, Eigen::VectorXd initial, int buffer);
  static BlockType type();
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void update(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  double maximum_delay_;
};

void register_transport_delay_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
