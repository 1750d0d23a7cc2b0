// Sources: blocks without inputs.
//   Constant  y = value                                   (constant: computed once)
//   Step      y = before for t < time, after for t >= time (continuous; a zero crossing
//             at t = time; a solver stage at t = time belongs to the step ending there,
//             and sees before)
//   Sine      y = amplitude*sin(2*pi*frequency*t + phase) + bias   (frequency in Hz)
//   Clock     y = t
//   Ramp      y = initial for t < start, initial + slope*(t - start) from start on (a zero
//             crossing at t = start, where the slope changes, as Step's)
//   Chirp     y = amplitude*sin(2*pi*(f0*t + (f1 - f0)/(2*duration)*t^2)): the frequency
//             sweeps linearly from f0 at t = 0 to f1 at t = duration, and on at that rate
// Vector parameters give vector outputs; scalars expand against vectors.
// The periodic generators (PulseGenerator, SignalGenerator, RepeatingSequence) are in
// waveforms.h.
#pragma once

#include <initializer_list>

#include "blockflow/registry.h"

namespace blockflow::blocks {

class Constant final : public Block {
 public:
  // <block type="Constant" name="c" value="1, 2"/>
  explicit Constant(Eigen::VectorXd value);
  void output(Context& c) const override;

 private:
  Eigen::VectorXd value_;
};

class Step final : public Block {
 public:
  // <block type="Step" name="r" time="0.1" before="0" after="1"/>
  Step(double time, Eigen::VectorXd before, Eigen::VectorXd after);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  double time_;
  Eigen::VectorXd before_, after_;
};

class Sine final : public Block {
 public:
  // <block type="Sine" name="yd" amplitude="1" frequency="0.25"/>
  Sine(Eigen::VectorXd amplitude, Eigen::VectorXd frequency, Eigen::VectorXd phase,
       Eigen::VectorXd bias);
  void output(Context& c) const override;

 private:
  Eigen::VectorXd amplitude_, omega_, phase_, bias_;
};

class Clock final : public Block {
 public:
  // <block type="Clock" name="t"/>
  Clock();
  void output(Context& c) const override { c.output_value(0) = c.time(); }
};

class Ramp final : public Block {
 public:
  // <block type="Ramp" name="r" slope="2" start="0.5" initial="1"/>
  Ramp(Eigen::VectorXd slope, Eigen::VectorXd start, Eigen::VectorXd initial);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  Eigen::VectorXd slope_, start_, initial_;
};

class Chirp final : public Block {
 public:
  // <block type="Chirp" name="sweep" amplitude="1" f0="0.1" f1="10" duration="20"/>
  Chirp(Eigen::VectorXd amplitude, Eigen::VectorXd f0, Eigen::VectorXd f1,
        Eigen::VectorXd duration);
  void output(Context& c) const override;

 private:
  Eigen::VectorXd amplitude_, f0_, rate_;  // rate_: (f1 - f0)/(2*duration)
};

void register_source_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
