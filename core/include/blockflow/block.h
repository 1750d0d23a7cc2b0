// The block author's interface: a block declares its ports, sample time and states, and
// computes its outputs, discrete updates and derivatives from a Context. The engine
// schedules every block from these declarations alone; it knows no block type.
//
//   class Gain final : public Block {
//    public:
//     explicit Gain(double k) : k_(k) {
//       declare_input("u");             // width inherited from what drives it
//       declare_output("y");            // width inherited from the input
//       declare_sample_time(SampleTime::inherited());
//     }
//     void output(Context& c) const override { c.output(0) = k_ * c.input(0); }
//    private:
//     double k_;
//   };
//
// A block holds its parameters only. Everything that changes during a run (states, held
// outputs) lives in the per-run state the Context points into, so one compiled block serves
// many runs, on several threads at once: the run-time methods are const.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "blockflow/sample_time.h"

namespace blockflow {

inline constexpr int kInheritedWidth = -1;

enum class Feedthrough {
  kDirect,  // the input's current value is used to compute the outputs (Gain, Sum)
  kNone,    // outputs depend on the states only (Integrator, UnitDelay): breaks loops
};

struct PortDeclaration {
  std::string name;
  int width = kInheritedWidth;
  Feedthrough feedthrough = Feedthrough::kDirect;  // inputs only
};

// Where a port's values live in the run's signal buffer.
struct SignalSlice {
  int offset = 0;
  int width = 0;
};

// A block's view of the run at one evaluation: time, inputs, outputs and its own states.
class Context {
 public:
  using ConstVector = Eigen::Map<const Eigen::VectorXd>;
  using Vector = Eigen::Map<Eigen::VectorXd>;

  double time() const { return time_; }

  int input_width(int port) const { return inputs_[port].width; }
  int output_width(int port) const { return outputs_[port].width; }
  ConstVector input(int port) const {
    return ConstVector(signals_ + inputs_[port].offset, inputs_[port].width);
  }
  Vector output(int port) const {
    return Vector(signals_ + outputs_[port].offset, outputs_[port].width);
  }
  // Scalar shortcuts for element 0.
  double input_value(int port) const { return signals_[inputs_[port].offset]; }
  double& output_value(int port) const { return signals_[outputs_[port].offset]; }

  // True at major steps (the outputs the log and the discrete blocks see); false at the
  // solver's stages in between.
  bool major_step() const { return major_step_; }
  // True at the stages of a solver that locates zero crossings: a block with modes (a
  // saturation's limits, a sign) must keep the mode it chose at the last major step, so
  // that the solver integrates a smooth function and the engine finds the switch.
  bool hold_mode() const { return hold_mode_; }

  Vector continuous_state() const { return Vector(continuous_state_, continuous_size_); }
  Vector derivatives() const { return Vector(derivatives_, continuous_size_); }
  Vector discrete_state() const { return Vector(discrete_state_, discrete_size_); }

  // Engine side: a Context is assembled by the simulator for each call.
  struct Pointers {
    double* signals = nullptr;
    const SignalSlice* inputs = nullptr;
    const SignalSlice* outputs = nullptr;
    double* continuous_state = nullptr;
    double* derivatives = nullptr;
    int continuous_size = 0;
    double* discrete_state = nullptr;
    int discrete_size = 0;
    bool major_step = true;
    bool hold_mode = false;
  };
  Context(double time, const Pointers& p)
      : time_(time),
        signals_(p.signals),
        inputs_(p.inputs),
        outputs_(p.outputs),
        continuous_state_(p.continuous_state),
        derivatives_(p.derivatives),
        continuous_size_(p.continuous_size),
        discrete_state_(p.discrete_state),
        discrete_size_(p.discrete_size),
        major_step_(p.major_step),
        hold_mode_(p.hold_mode) {}

 private:
  double time_;
  double* signals_;
  const SignalSlice* inputs_;
  const SignalSlice* outputs_;
  double* continuous_state_;
  double* derivatives_;
  int continuous_size_;
  double* discrete_state_;
  int discrete_size_;
  bool major_step_;
  bool hold_mode_;
};

// What configure() sees and declares once every port width is known.
class Configuration {
 public:
  Configuration(std::span<const int> input_widths, std::span<const int> output_widths)
      : inputs_(input_widths), outputs_(output_widths) {}

  int input_width(int port) const { return inputs_[port]; }
  int output_width(int port) const { return outputs_[port]; }
  int input_count() const { return static_cast<int>(inputs_.size()); }
  int output_count() const { return static_cast<int>(outputs_.size()); }

  void set_continuous_state_size(int n) { continuous_size_ = n; }
  // Discrete state also holds a continuous block's modes (see Context::hold_mode).
  void set_discrete_state_size(int n) { discrete_size_ = n; }
  // Functions of the inputs and states whose sign changes the engine locates in time.
  void set_zero_crossing_count(int n) { zero_crossing_count_ = n; }
  int continuous_state_size() const { return continuous_size_; }
  int discrete_state_size() const { return discrete_size_; }
  int zero_crossing_count() const { return zero_crossing_count_; }

 private:
  std::span<const int> inputs_;
  std::span<const int> outputs_;
  int continuous_size_ = 0;
  int discrete_size_ = 0;
  int zero_crossing_count_ = 0;
};

class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  const std::vector<PortDeclaration>& inputs() const { return inputs_; }
  const std::vector<PortDeclaration>& outputs() const { return outputs_; }
  const SampleTime& sample_time() const { return sample_time_; }

  // --- Compile time --------------------------------------------------------------------
  // Fills the inherited (kInheritedWidth) entries of `outputs` from the input widths known
  // so far (kInheritedWidth where still unknown). Called repeatedly until nothing changes.
  // Default: the widest known input, or 1 for a block without inputs.
  virtual void infer_output_widths(std::span<const int> inputs, std::span<int> outputs) const;

  // Called once, with every width known: check the widths (throw BlockError naming the
  // port) and declare the state sizes. Default: every input as wide as output 0 or scalar.
  virtual void configure(Configuration& config);

  // --- Run time --------------------------------------------------------------------------
  // Sets the initial states.
  virtual void initialize(Context&) const {}
  // Computes the outputs (at every major step for continuous blocks, at each hit for
  // discrete ones, once for constant ones).
  virtual void output(Context& context) const = 0;
  // Discrete blocks: the state update at a hit, after every block's outputs.
  virtual void update(Context&) const {}
  // Blocks with continuous state: writes dx/dt into context.derivatives().
  virtual void derivatives(Context&) const {}
  // Blocks that declared zero crossings: writes each function's value into g. A sign
  // change between two major steps makes the engine end the step where it happens.
  virtual void zero_crossings(Context&, std::span<double> /*g*/) const {}

 protected:
  Block() = default;
  // Each returns the port's 0-based index.
  int declare_input(std::string name, int width = kInheritedWidth,
                    Feedthrough feedthrough = Feedthrough::kDirect);
  int declare_output(std::string name, int width = kInheritedWidth);
  void declare_sample_time(SampleTime sample_time) { sample_time_ = sample_time; }

 private:
  std::vector<PortDeclaration> inputs_;
  std::vector<PortDeclaration> outputs_;
  SampleTime sample_time_ = SampleTime::inherited();
};

}  // namespace blockflow
