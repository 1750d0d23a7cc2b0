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
// A block holds its parameters only. Everything that changes during a run (states, modes,
// scratch, held outputs) lives in the per-run state the Context points into, so one compiled
// block serves many runs, on several threads at once: the run-time methods are const.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "blockflow/detail/block_internals.h"
#include "blockflow/export.h"
#include "blockflow/sample_time.h"

BLOCKFLOW_API_BEGIN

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
inline constexpr int kNotAlgebraic = -1;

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
  // Outputs only: for an algebraic output (see Block::declare_algebraic_output), the input
  // the engine drives to zero by choosing this output's value; else kNotAlgebraic.
  int algebraic_residual = kNotAlgebraic;
};

// Where a port's values live in the run's signal buffer.
struct SignalSlice {
  int offset = 0;
  int width = 0;
};

// What a block holds for the length of one run that is not numbers (Drake's abstract state):
// an imported model's instance, an open file. Made by Block::make_run_resource() at the
// start of each run and destroyed at its end, so that runs on several threads hold their own.
class RunResource {
 public:
  virtual ~RunResource() = default;
};

// A block's view of the run at one evaluation: time, inputs, outputs and its own states.
//
// What a block keeps from one call to the next lives in the run, in one of three kinds:
//   continuous_state()  x, which the solver integrates from derivatives(): read-only here;
//                       initialize() sets it (InitialContext)
//   discrete_state()    x(k) of a discrete block: set by initialize(), changed by update()
//                       only, read by output()
//   modes()             what output() chose at the last major step (a saturation's limit,
//                       a sign), held while hold_mode() is true
// and scratch() is none of them: what output() leaves for derivatives() or update() of the
// same evaluation, which follow it (an intermediate result computed once). Each is as large
// as configure() declared. resource() is the block's RunResource, if it holds one.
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
  // True at the major step that ends a step just past a located zero crossing, and at the
  // evaluation after a block reset its state: where a signal may have jumped since the last
  // major step (a delay's history keeps it apart).
  bool after_crossing() const { return evaluation_->after_crossing; }

  // From output() at a major step: ends the run successfully at this instant, once every
  // block's outputs are computed and the row written (Simulink's Stop Simulation). Ignored
  // at the solver's stages.
  void stop_run() const {
    if (evaluation_->major_step && evaluation_->stop != nullptr) *evaluation_->stop = ports_;
  }

  ConstVector continuous_state() const {
    return ConstVector(evaluation_->state + continuous_offset_, ports_[states_].width);
  }
  Vector derivatives() const {
    return Vector(evaluation_->derivatives + continuous_offset_, ports_[states_].width);
  }
  Vector discrete_state() const { return slice_of(evaluation_->discrete_state, kDiscrete); }
  Vector modes() const { return slice_of(evaluation_->modes, kModes); }
  Vector scratch() const { return slice_of(evaluation_->scratch, kScratch); }
  // The run's object of a block that set_holds_run_resource(); else null.
  RunResource* resource() const {
    const SignalSlice& s = ports_[states_ + kResource];
    return s.width > 0 ? evaluation_->resources[s.offset] : nullptr;
  }

 private:
  friend struct detail::ContextAccess;
  friend class InitialContext;
  friend class ResetContext;
  Context(const SignalSlice* ports, int states, const detail::Evaluation* evaluation)
      : ports_(ports),
        evaluation_(evaluation),
        states_(states),
        continuous_offset_(ports[states].offset) {}

  const SignalSlice& input_slice(int port) const { return ports_[-1 - port]; }
  // The block's slices after its ports, in this order (see detail/context_layout.h).
  enum Kept { kContinuous, kDiscrete, kModes, kScratch, kResource };
  // The block's part of one of the run's per-block vectors.
  Vector slice_of(double* run_vector, Kept kind) const {
    const SignalSlice& s = ports_[states_ + kind];
    return Vector(run_vector + s.offset, s.width);
  }

  const SignalSlice* ports_;
  const detail::Evaluation* evaluation_;
  int states_;
  int continuous_offset_;
};

// What initialize() sees: a Context whose continuous state it sets. The only one: later
// the state is the solver's, and a block that wrote it elsewhere would change what the
// solver integrates behind its back.
class InitialContext : public Context {
 public:
  Vector continuous_state() const {
    return Vector(evaluation_->state + continuous_offset_, ports_[states_].width);
  }

 private:
  friend struct detail::ContextAccess;
  explicit InitialContext(const Context& context) : Context(context) {}
};

// What reset() sees at a major step: a Context whose continuous state it may set (an
// integrator reset on an edge, or held at its limit) and whose modes it may change (what it
// remembers of the signal whose edges it watches).
class ResetContext : public Context {
 public:
  Vector continuous_state() const {
    return Vector(evaluation_->state + continuous_offset_, ports_[states_].width);
  }

 private:
  friend struct detail::ContextAccess;
  explicit ResetContext(const Context& context) : Context(context) {}
};

// A block's partial derivatives at one evaluation (Block::jacobian): those of what
// derivatives() writes, x' = f(x, u), and of the outputs output() computes, y = g(x, u), with
// respect to the block's own continuous state x and its inputs u (the A, B, C and D of a
// linearization). Indices are 0-based: an element of the state, or of a port. An entry not
// given is zero; an entry given twice is the sum.
class BlockJacobian {
 public:
  static constexpr int kState = -1;  // Entry::of_port of a derivative, by_port of a state
  struct Entry {
    int of_port;     // the output port, or kState: derivative of_element
    int of_element;  // of the port, or of the state
    int by_port;     // the input port, or kState: state by_element
    int by_element;
    double value;
  };

  // d x'[state] / d x[by_state]
  void derivative_by_state(int state, int by_state, double value) {
    entries_.push_back({kState, state, kState, by_state, value});
  }
  // d x'[state] / d u_input[element]
  void derivative_by_input(int state, int input, int element, double value) {
    entries_.push_back({kState, state, input, element, value});
  }
  // d y_output[element] / d x[by_state]
  void output_by_state(int output, int element, int by_state, double value) {
    entries_.push_back({output, element, kState, by_state, value});
  }
  // d y_output[element] / d u_input[input_element]: only for an input the output depends on
  // (declare_output's depends_on).
  void output_by_input(int output, int element, int input, int input_element, double value) {
    entries_.push_back({output, element, input, input_element, value});
  }

  const std::vector<Entry>& entries() const { return entries_; }
  void clear() { entries_.clear(); }

 private:
  std::vector<Entry> entries_;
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

  // What the block keeps from one call to the next, and its scratch (see Context).
  void set_continuous_state_size(int n) { continuous_size_ = n; }
  void set_discrete_state_size(int n) { discrete_size_ = n; }
  void set_mode_count(int n) { mode_count_ = n; }
  void set_scratch_size(int n) { scratch_size_ = n; }
  // Functions of the inputs and states whose sign changes the engine locates in time.
  void set_zero_crossing_count(int n) { zero_crossing_count_ = n; }
  // A discrete state that remembers past major steps (Simulink's Memory, Derivative,
  // Transport Delay): at the continuous rate, update() runs after every major step's
  // outputs, and a constant input makes the block continuous, not constant. Without it a
  // discrete state needs a discrete rate, where update() runs at the rate's hits.
  void set_updated_at_major_steps() { updated_at_major_steps_ = true; }
  // The block may set its continuous state at a major step (Block::reset): an event.
  void set_resets_state() { resets_state_ = true; }
  // The block gives its partial derivatives (Block::jacobian).
  void set_supplies_jacobian() { supplies_jacobian_ = true; }
  // The block holds an object for each run (Block::make_run_resource).
  void set_holds_run_resource() { holds_run_resource_ = true; }
  // The block has time events of its own, at times it knows only while it runs
  // (Block::next_time_event): the solver steps to each.
  void set_has_time_events() { has_time_events_ = true; }
  int continuous_state_size() const { return continuous_size_; }
  int discrete_state_size() const { return discrete_size_; }
  int mode_count() const { return mode_count_; }
  int scratch_size() const { return scratch_size_; }
  int zero_crossing_count() const { return zero_crossing_count_; }
  bool updated_at_major_steps() const { return updated_at_major_steps_; }
  bool resets_state() const { return resets_state_; }
  bool supplies_jacobian() const { return supplies_jacobian_; }
  bool holds_run_resource() const { return holds_run_resource_; }
  bool has_time_events() const { return has_time_events_; }

 private:
  std::span<const int> inputs_;
  std::span<const int> outputs_;
  int continuous_size_ = 0;
  int discrete_size_ = 0;
  int mode_count_ = 0;
  int scratch_size_ = 0;
  int zero_crossing_count_ = 0;
  bool updated_at_major_steps_ = false;
  bool resets_state_ = false;
  bool supplies_jacobian_ = false;
  bool holds_run_resource_ = false;
  bool has_time_events_ = false;
};

// Its allocation functions place a compiled model's blocks side by side (block_arena.h).
class Block : public detail::ArenaAllocated {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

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

  // What this block is made of where its type's spec sheet cannot say (an FMU's variables),
  // as lines of text for `blockflow blocks DIAGRAM`; empty for most blocks.
  virtual std::string describe() const { return {}; }

  // --- Run time --------------------------------------------------------------------------
  // What each call may change of the run, besides what it reads (see Context):
  //   initialize     the continuous and discrete states
  //   output         the outputs; the modes at a major step; the scratch
  //   update         the discrete state
  //   derivatives    the derivatives
  //   reset          the continuous state and the modes
  //   jacobian       nothing (it reads what output() reads)
  // and nothing else: the engine calls them in whatever order and as often as its schedules
  // need, relying on that.
  //
  // Blocks that set_holds_run_resource(): what Context::resource() gives in one run, made at
  // its start before initialize() and destroyed when it ends (returned, stopped or failed).
  virtual std::unique_ptr<RunResource> make_run_resource() const { return nullptr; }
  // Sets the initial states, at the start of each run (modes and scratch start at 0).
  virtual void initialize(InitialContext&) const {}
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
  // Discrete blocks with discrete state: the update x(k) -> x(k+1) at a hit, after the
  // outputs of every block at the hit (at least those of the block and of what it reads or
  // is read by), so after the block's own output() there: it may read the scratch that left.
  // A continuous block that set_updated_at_major_steps(): the same after every major step
  // (its inputs are then those of the major step, whatever its feedthrough).
  virtual void update(Context&) const {}
  // Blocks with continuous state: writes dx/dt into context.derivatives(). Called after
  // output() at the same time and state: it may read the scratch that left.
  virtual void derivatives(Context&) const {}
  // Blocks that declared zero crossings: writes each function's value into g. A sign
  // change between two major steps makes the engine end the step where it happens.
  virtual void zero_crossings(Context&, std::span<double> /*g*/) const {}
  // Blocks that set_resets_state(): at every major step, after every block's outputs (and
  // the row they make), may set the continuous state to a new value and change the modes;
  // returns true if it changed the state or what its outputs show. Each block's reset() reads the
  // outputs of before any reset at the instant. After a reset the engine computes the outputs again
  // at the same time, writes a second row there, and restarts the solver: an event
  // (docs/events.md). Locate the instant with a zero crossing; the updates of discrete blocks
  // follow, from the outputs after the reset.
  virtual bool reset(ResetContext&) const { return false; }
  // Blocks that set_has_time_events(): after each major step, the time of the block's next
  // event (an imported model's nextEventTime), or infinity. The solver ends a step there,
  // exactly, as at a hit, and the block handles it in reset() at that major step.
  virtual double next_time_event(const Context&) const {
    return std::numeric_limits<double>::infinity();
  }
  // Blocks that set_supplies_jacobian(): adds to `jacobian` the partial derivatives of
  // derivatives() and of the computed outputs (not state outputs) at the context's time,
  // state and inputs (BlockJacobian), exactly where the block can (a linear block's
  // matrices), else as accurately as it can. Returns false where it cannot give them (a
  // partial that is not finite there): the engine then differentiates the model
  // numerically for that Jacobian. The stiff solvers (cvode, rosenbrock23) use these where
  // every block on the path from a state to a derivative gives them.
  virtual bool jacobian(const Context&, BlockJacobian&) const { return false; }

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
  // An algebraic output z (Simulink's Algebraic Constraint): its value is not computed by
  // output() but chosen by the engine, at every evaluation, so that input `residual` (as
  // wide) is zero, by Newton's method on the algebraic loop that input and z must form
  // through direct feedthrough (a DAE solver integrates z instead, see DaeSystem).
  // output() does not write it; initialize() may, a first guess (else 0); each solve
  // starts from the last one's value.
  int declare_algebraic_output(std::string name, int residual, int width = kInheritedWidth);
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

BLOCKFLOW_API_END
