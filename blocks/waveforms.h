// Periodic sources: blocks without inputs whose output repeats.
//   PulseGenerator     y = amplitude while (t - delay) mod period < duty/100*period, for
//                      t >= delay; 0 otherwise (each edge a zero crossing)
//   SignalGenerator    sine, square, sawtooth or triangle of amplitude and frequency [Hz]
//                      (the square's and sawtooth's jumps and the triangle's corners
//                      zero crossings)
//   RepeatingSequence  the piecewise-linear curve through (times, values), repeated with
//                      period = the last time (each breakpoint a zero crossing)
// The jumps and corners are exact as Step's are: under an error-controlled solver each edge is a
// zero crossing (the function t - e, e the next edge, held with the mode between major steps), so
// no step crosses an edge; a major step at an edge sees the value after it, a solver stage there
// the value before (a fixed-step method keeps its order when the edges are grid points). Vector
// parameters give vector outputs; scalars expand against vectors.
#pragma once

#include <string>

#include "blockflow/registry.h"

namespace blockflow::blocks {

class PulseGenerator final : public Block {
 public:
  // <block type="PulseGenerator" name="p" amplitude="2" period="1" duty="25" delay="0.5"/>
  PulseGenerator(const Eigen::VectorXd& amplitude, const Eigen::VectorXd& period,
                 const Eigen::VectorXd& duty, const Eigen::VectorXd& delay);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

  // Element i's edge n (n = 0, 1, ...): rising at even n, falling at odd n. Public for the
  // tests: the times the engine must land on.
  double edge(int i, double n) const;

 private:
  // The index of element i's next edge at t: the first edge after t at a major step (an
  // edge at t is passed), at or after t at a stage.
  double next_edge(int i, double t, bool major) const;
  // Expanded to the output's width.
  Eigen::VectorXd amplitude_, period_, width_, delay_;
};

class SignalGenerator final : public Block {
 public:
  enum class Waveform { kSine, kSquare, kSawtooth, kTriangle };
  // <block type="SignalGenerator" name="g" waveform="square" amplitude="1" frequency="2"/>
  SignalGenerator(const std::string& waveform, const Eigen::VectorXd& amplitude,
                  const Eigen::VectorXd& frequency);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  bool has_edges() const { return waveform_ != Waveform::kSine; }
  // Element i's edge n (any integer n): the square's jumps at n/(2f), the sawtooth's at
  // (n - 1/2)/f, the triangle's corners at (n - 1/2)/(2f).
  double edge(int i, double n) const;
  double next_edge(int i, double t, bool major) const;
  Waveform waveform_;
  Eigen::VectorXd amplitude_, frequency_;  // expanded to the output's width
};

class RepeatingSequence final : public Block {
 public:
  // <block type="RepeatingSequence" name="saw" times="0, 1, 2" values="0, 1, 0"/>
  RepeatingSequence(Eigen::VectorXd times, Eigen::VectorXd values);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  // Edge n: breakpoint n mod (size - 1) of period floor(n / (size - 1)).
  double edge(double n) const;
  double next_edge(double t, bool major) const;
  Eigen::VectorXd times_, values_;
  double period_ = 0;
};

void register_waveform_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
