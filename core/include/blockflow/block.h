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

#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "blockflow/sample_time.h"

namespace blockflow {

inline constexpr int kInheritedWidth = -1;

// Caps on what a diagram may ask for, so that a hostile or mistyped file gets an error
// instead of exhausting memory: ports per block, elements per signal and in all signals.
inline constexpr int kMaxPorts = 1 << 16;
inline constexpr int kMaxWidth = 1 << 26;
inline constexpr std::int64_t kMaxSignalElements = std::int64_t{1} << 27;  // 1 GiB of doubles

enum class Feedthrough {
  kDirect,  // the input's current value is used to compute the outputs (Gain, Sum)
  kNone,    // outputs depend on the states only (Integrator, UnitDelay): breaks loops
};

inline constexpr int kNotState = -1;

// Which of its block's inputs an output's value at an instant depends on (its direct
// feedthrough), as Drake and Simulink resolve it per output port: the engine orders the
// outputs and finds algebraic loops from these, so a block whose state output is fed back
// to an input another output reads directly is no loop.
class DependsOn {
 public:
  // Every input declared Feedthrough::kDirect (the default).
  static DependsOn direct_inputs() { return DependsOn(true, {}); }
  // The block's states only (an integrator's, a delay's output).
  static DependsOn nothing() { return DependsOn(false, {}); }
  // These inputs (0-based indices), whatever their Feedthrough.
  static DependsOn inputs(std::vector<int> indices) { return DependsOn(false, std::move(indices)); }

  bool on_direct_inputs() const { return direct_inputs_; }
  const std::vector<int>& indices() const { return indices_; }

 private:
  DependsOn(bool direct_inputs, std::vector<int> indices)
      : direct_inputs_(direct_inputs), indices_(std::move(indices)) {}
  bool direct_inputs_;
  std::vector<int> indices_;
};

struct PortDeclaration {
  std::string name;
  int width = kInheritedWidth;
  Feedthrough feedthrough = Feedthrough::kDirect;  // inputs only
  // Outputs only: the element of the block's continuous state at which a state output
  // starts (see Block::declare_state_output), or kNotState.
  int state = kNotState;
  // Outputs only: what it depends on (a state output: nothing).
  DependsOn depends_on = DependsOn::direct_inputs();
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

  double time() const { return evaluation_->time; }

  int input_width(int port) const { return input_slice(port).width; }
  int output_width(int port) const { return ports_[port].width; }
  ConstVector input(int port) const {
    return ConstVector(evaluation_->signals + input_slice(port).offset, input_slice(port).width);
  }
  Vector output(int port) const {
    return Vector(evaluation_->signals + ports_[port].offset, ports_[port].width);
  }
  // Scalar shortcuts for element 0.
  double input_value(int port) const { return evaluation_->signals[input_slice(port).offset]; }
  double& output_value(int port) const { return evaluation_->signals[ports_[port].offset]; }

  // True at major steps (the outputs the log and the discrete blocks see); false at the
  // solver's stages in between.
  bool major_step() const { return evaluation_->major_step; }
  // True at the stages of a solver that locates zero crossings: a block with modes (a
  // saturation's limits, a sign) must keep the mode it chose at the last major step, so
  // that the solver integrates a smooth function and the engine finds the switch.
  bool hold_mode() const { return evaluation_->hold_mode; }

  Vector continuous_state() const {
    return Vector(evaluation_->state + continuous_offset_, ports_[states_].width);
  }
  Vector derivatives() const {
    return Vector(evaluation_->derivatives + continuous_offset_, ports_[states_].width);
  }
  Vector discrete_state() const {
    const SignalSlice& s = ports_[states_ + 1];
    return Vector(evaluation_->discrete_state + s.offset, s.width);
  }

  // --- Engine side ---------------------------------------------------------------------
  // What the Contexts of every block share. The first fields change from one evaluation
  // to the next: `state` and `derivatives` are the whole continuous state (and its
  // derivative) the call sees (a solver stage's, or the run's); `derivatives` may be null
  // outside derivative calls. The others are fixed for a run.
  struct Evaluation {
    double time = 0;
    double* state = nullptr;
    double* derivatives = nullptr;
    bool major_step = true;
    bool hold_mode = false;
    double* signals = nullptr;  // the signal buffer, which the ports are slices of
    double* discrete_state = nullptr;
  };
  // Built once per block for a run and read at every call, so it is small: a run of
  // 100 000 blocks reads its Contexts from memory at every pass. `ports` points at the
  // block's outputs in the run's array of slices, with its inputs just before them, last
  // first (input i at ports[-1 - i]: no count to read); ports[states] and ports[states + 1]
  // are its continuous and discrete state, as slices of the run's state vectors (for a
  // block without states, two empty slices the blocks share). The continuous state's offset
  // is also kept here, in what would be padding: an element of the state (x[0], dx[1]) is
  // then found without reading its slice.
  //
  // place() appends one block's slices to `ports` in that order; `ports` must begin with
  // the two shared empty slices. The block's Context is then
  // Context(ports.data() + placed.outputs, placed.states, evaluation), once `ports` no
  // longer moves.
  struct Placement {
    std::size_t outputs;  // index of its first output in `ports`
    int states;           // its states, relative to that
  };
  static Placement place(std::vector<SignalSlice>& ports, std::span<const SignalSlice> inputs,
                         std::span<const SignalSlice> outputs, SignalSlice continuous,
                         SignalSlice discrete);
  Context(const SignalSlice* ports, int states, const Evaluation* evaluation)
      : ports_(ports),
        evaluation_(evaluation),
        states_(states),
        continuous_offset_(ports[states].offset) {}

 private:
  const SignalSlice& input_slice(int port) const { return ports_[-1 - port]; }

  const SignalSlice* ports_;
  const Evaluation* evaluation_;
  int states_;
  int continuous_offset_;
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
  // A compiled model's blocks are placed side by side (see block_arena.h).
  static void* operator new(std::size_t size);
  static void* operator new(std::size_t size, std::align_val_t alignment);
  static void operator delete(void* object) noexcept;
  static void operator delete(void* object, std::align_val_t alignment) noexcept;

  const std::vector<PortDeclaration>& inputs() const { return declarations_->inputs; }
  const std::vector<PortDeclaration>& outputs() const { return declarations_->outputs; }
  const SampleTime& sample_time() const { return declarations_->sample_time; }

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
  // discrete ones, once for constant ones). Never called for a block whose outputs are all
  // state outputs; state outputs are never written. It may be called again at the same
  // time, state and inputs (a solver stage, a large model's parts) and must then give the
  // same outputs. A block whose outputs depend on different inputs (declare_output's
  // depends_on), with a path from one output back to an input another one depends on, is
  // called at each output's place in the order: a call before its inputs are computed
  // reads their values of the previous evaluation, and the outputs it then writes from
  // them are written again by the call after.
  virtual void output(Context& context) const = 0;
  // Discrete blocks: the state update at a hit, after the outputs of every block at the hit
  // (at least those of the block and of what it reads or is read by); it changes the
  // block's discrete state only.
  virtual void update(Context&) const {}
  // Blocks with continuous state: writes dx/dt into context.derivatives(). Called after
  // output() at the same time and state, so output() may leave it an intermediate result
  // in the discrete state.
  virtual void derivatives(Context&) const {}
  // Blocks that declared zero crossings: writes each function's value into g. A sign
  // change between two major steps makes the engine end the step where it happens.
  virtual void zero_crossings(Context&, std::span<double> /*g*/) const {}

 protected:
  Block() : declarations_(std::make_unique<Declarations>()) {}
  // Each returns the port's 0-based index.
  int declare_input(std::string name, int width = kInheritedWidth,
                    Feedthrough feedthrough = Feedthrough::kDirect);
  // An output's value depends on the inputs in `depends_on` at the same instant. A block
  // whose outputs depend on different inputs may have output() called more than once in one
  // evaluation: where each output is due (see output()).
  int declare_output(std::string name, int width = kInheritedWidth,
                     DependsOn depends_on = DependsOn::direct_inputs());
  // An output that is the block's continuous state from element `first_state` on, as wide
  // as the port: y = x[first_state, first_state + width). Its readers read the state where
  // the engine keeps it, so output() does not write it and a solver stage copies nothing
  // (Drake's state output port). The compiler checks that the state is that large.
  int declare_state_output(std::string name, int first_state, int width = kInheritedWidth);
  void declare_sample_time(SampleTime sample_time) { declarations_->sample_time = sample_time; }

 private:
  // Held apart, so that a block's own members share a cache line with its vtable pointer:
  // the run reads those, never the declarations.
  struct Declarations {
    std::vector<PortDeclaration> inputs;
    std::vector<PortDeclaration> outputs;
    SampleTime sample_time = SampleTime::inherited();
  };
  std::unique_ptr<Declarations> declarations_;
};

}  // namespace blockflow
