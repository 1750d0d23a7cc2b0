// Writing a plugin in C++: a shared library of block types that `blockflow --plugin FILE` (or
// BLOCKFLOW_PLUGIN_PATH) loads at run time.
//
//   #include <blockflow/plugin.h>
//
//   void register_friction_blocks(blockflow::BlockRegistry& registry) {
//     registry.add({"CoulombViscous", "static friction", {...parameters}, {...inputs},
//                   {...outputs}, factory});
//   }
//   BLOCKFLOW_PLUGIN("friction", register_friction_blocks)
//
// The blocks are written as the built-in ones are (Block, declare_input, Context, the
// registry: block.h documents each call), but this header is all a plugin includes and
// links: a layer over the C boundary of blockflow/plugin_abi.h, compiled into the plugin.
// No C++ type, exception or allocation crosses to blockflow, so a plugin built with another
// compiler, standard library or Eigen runs in any blockflow of the same ABI major version.
// Its names live in an inline namespace of their own, never blockflow's internal ones: do
// not include blockflow's other headers in a plugin. The small types block.h, registry.h,
// parameters.h and error.h also declare (DependsOn, ParameterSpec, BlockType, BlockError,
// ...) are declared here again on purpose, the same to their users: a plugin compiled
// against the engine's own would depend on its layout.
//
// What the C boundary does not carry: ParameterValues::numbers_in_scope() (for a block that
// compiles its own expressions), and SampleTime's hit arithmetic (a plugin declares one).
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "blockflow/plugin_abi.h"

// Hidden, whatever the plugin's build says: two plugins' copies of this layer (its host
// pointer, its registry) must never be merged by the dynamic loader.
#if defined(__GNUC__)
#define BLOCKFLOW_PLUGIN_LAYER __attribute__((visibility("hidden")))
#else
#define BLOCKFLOW_PLUGIN_LAYER
#endif

namespace blockflow {
inline namespace plugin_v1 BLOCKFLOW_PLUGIN_LAYER {

inline constexpr int kInheritedWidth = BF_INHERITED_WIDTH;

enum class Feedthrough {
  kDirect,  // the input's current value is used to compute the outputs
  kNone,    // outputs depend on the states only: breaks loops
};

// Which inputs an output depends on at the same instant (block.h).
class DependsOn {
 public:
  static DependsOn direct_inputs() { return DependsOn(true, {}); }
  static DependsOn nothing() { return DependsOn(false, {}); }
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
};

enum class ParameterKind {
  kScalar = BF_SCALAR,
  kVector = BF_VECTOR,
  kMatrix = BF_MATRIX,
  kText = BF_TEXT
};

struct ParameterSpec {
  std::string name;
  ParameterKind kind = ParameterKind::kScalar;
  std::optional<std::string> default_value;  // absent: the parameter is required
  std::string doc;                           // one line, with units
};

struct PortDoc {
  std::string name;
  std::string doc;
};

// Thrown by a block (from its constructor or configure()) about its own parameters or
// ports: blockflow adds the block's name, type and line (that of `parameter`, if given).
class BlockError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  BlockError(const std::string& message, std::string parameter)
      : std::runtime_error(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

// When a block runs (sample_time.h); a discrete one's period and offset are checked by
// blockflow when the block declares it.
class SampleTime {
 public:
  enum class Kind { kContinuous, kDiscrete, kInherited, kConstant };
  static SampleTime continuous() { return {Kind::kContinuous, 0, 0}; }
  static SampleTime inherited() { return {Kind::kInherited, 0, 0}; }
  static SampleTime constant() { return {Kind::kConstant, 0, 0}; }
  static SampleTime discrete(double period, double offset = 0) {
    return {Kind::kDiscrete, period, offset};
  }
  // A `sample_time` parameter: "PERIOD" or "PERIOD, OFFSET".
  static SampleTime periodic(const Eigen::VectorXd& value) {
    if (value.size() == 1 && value[0] == -1) {
      throw BlockError("sample_time -1 (inherited) is not for this block: it needs its period");
    }
    if (value.size() < 1 || value.size() > 2 || !(value[0] > 0)) {
      throw BlockError("sample_time must be a positive period, or PERIOD, OFFSET");
    }
    return discrete(value[0], value.size() == 2 ? value[1] : 0.0);
  }
  // The same, or -1: inherited.
  static SampleTime periodic_or_inherited(const Eigen::VectorXd& value) {
    if (value.size() == 1 && value[0] == -1) return inherited();
    if (value.size() < 1 || value.size() > 2 || !(value[0] > 0)) {
      throw BlockError(
          "sample_time must be a positive period, or PERIOD, OFFSET, or -1 (inherited)");
    }
    return periodic(value);
  }
  Kind kind() const { return kind_; }
  double period() const { return period_; }
  double offset() const { return offset_; }

 private:
  SampleTime(Kind kind, double period, double offset)
      : kind_(kind), period_(period), offset_(offset) {}
  Kind kind_;
  double period_, offset_;
};

class Block;

namespace detail {

// The host's functions, from the plugin's first call on.
inline const bf_host* host = nullptr;
// The setup of the block being made: its constructor's declare_* go there.
inline thread_local bf_setup* current_setup = nullptr;

// Thrown where the host already said why a call fails (a declaration it refused).
struct HostSaid {};

// Runs `body` for the function that got handle `call`, turning what it throws into the
// status and message of the C boundary.
template <typename Body>
int guarded(const void* call, Body&& body) noexcept {
  try {
    body();
    return BF_OK;
  } catch (const HostSaid&) {
    return BF_ERROR;
  } catch (const BlockError& e) {
    host->error(call, e.what());
    return BF_ERROR;
  } catch (const std::exception& e) {
    host->error(call, e.what());
    return BF_EXCEPTION;
  } catch (...) {
    host->error(call, "an exception that is not a std::exception");
    return BF_EXCEPTION;
  }
}

struct Thunks;

}  // namespace detail

// Where a block was written (ParameterValues::where): empty outside a diagram.
struct SourceLocation {
  std::string file;
  int line = 0;
};

// The evaluated parameters a factory builds a block from (parameters.h). Valid during the
// factory's call only.
class ParameterValues {
 public:
  double scalar(std::string_view name) const {
    const bf_parameter_value v = get(name, "a scalar", ParameterKind::kScalar);
    return v.numbers[0];
  }
  Eigen::VectorXd vector(std::string_view name) const {
    const bf_parameter_value v = get(name, "numbers", std::nullopt);
    return Eigen::Map<const Eigen::VectorXd>(v.numbers, Eigen::Index{v.rows} * v.cols);
  }
  Eigen::MatrixXd matrix(std::string_view name) const {
    const bf_parameter_value v = get(name, "numbers", std::nullopt);
    return Eigen::Map<const Eigen::MatrixXd>(v.numbers, v.rows, v.cols);
  }
  bool has_rows(std::string_view name) const { return get(name).has_rows != 0; }
  std::string text(std::string_view name) const { return get(name).text; }
  SourceLocation where() const {
    int line = 0;
    const char* file = detail::host->diagram_file(setup_, &line);
    return {file != nullptr ? file : "", line};
  }

 private:
  friend struct detail::Thunks;
  explicit ParameterValues(const bf_setup* setup) : setup_(setup) {}

  // `numbers`: any kind but text; `kind`: exactly that one.
  bf_parameter_value get(std::string_view name, const char* what = nullptr,
                         std::optional<ParameterKind> kind = std::nullopt) const {
    const std::string key(name);
    bf_parameter_value v{};
    v.struct_size = sizeof v;
    if (detail::host->parameter(setup_, key.c_str(), &v) != BF_OK) {
      throw std::logic_error("block asked for undeclared parameter '" + key + "'");
    }
    const bool text = v.kind == BF_TEXT;
    if (what != nullptr && (kind ? v.kind != static_cast<int>(*kind) : text)) {
      throw std::logic_error("parameter '" + key + "' is not " + what);
    }
    return v;
  }
  const bf_setup* setup_;
};

// A block's view of the run at one evaluation (block.h's Context).
class Context {
 public:
  using ConstVector = Eigen::Map<const Eigen::VectorXd>;
  using Vector = Eigen::Map<Eigen::VectorXd>;

  double time() const { return detail::host->time(context_); }
  int input_width(int port) const { return static_cast<int>(input(port).size()); }
  int output_width(int port) const { return static_cast<int>(output(port).size()); }
  ConstVector input(int port) const {
    int width = 0;
    const double* values = detail::host->input(context_, port, &width);
    return ConstVector(values, width);
  }
  Vector output(int port) const {
    int width = 0;
    double* values = detail::host->output(context_, port, &width);
    return Vector(values, width);
  }
  double input_value(int port) const { return *port_data(detail::host->input, "input", port); }
  double& output_value(int port) const { return *port_data(detail::host->output, "output", port); }

  bool major_step() const { return (detail::host->flags(context_) & BF_MAJOR_STEP) != 0; }
  bool hold_mode() const { return (detail::host->flags(context_) & BF_HOLD_MODE) != 0; }
  bool after_crossing() const { return (detail::host->flags(context_) & BF_AFTER_CROSSING) != 0; }
  void stop_run() const { detail::host->stop_run(context_); }

  ConstVector continuous_state() const {
    int size = 0;
    const double* x = detail::host->continuous_state(context_, &size);
    return ConstVector(x, size);
  }
  Vector derivatives() const { return vector(BF_DERIVATIVES); }
  Vector discrete_state() const { return vector(BF_DISCRETE_STATE); }
  Vector modes() const { return vector(BF_MODES); }
  Vector scratch() const { return vector(BF_SCRATCH); }

 protected:
  friend struct detail::Thunks;
  explicit Context(bf_context* context) : context_(context) {}
  // A port's first element: a port the block lacks, or an empty one, is an error, not a read
  // through NULL.
  template <typename Data>
  Data* port_data(Data* (*get)(const bf_context*, int, int*), const char* what, int port) const {
    int width = 0;
    Data* data = get(context_, port, &width);
    if (data == nullptr || width == 0) {
      throw std::out_of_range(std::string(what) + " " + std::to_string(port) +
                              (data == nullptr ? ": the block has no such port" : " is empty"));
    }
    return data;
  }
  Vector vector(int which) const {
    int size = 0;
    double* v = detail::host->vector(context_, which, &size);
    return Vector(v, size);
  }
  bf_context* context_;
};

// What initialize() sees: its continuous state is the block's to set.
class InitialContext : public Context {
 public:
  Vector continuous_state() const { return vector(BF_CONTINUOUS_STATE); }

 private:
  friend struct detail::Thunks;
  using Context::Context;
};

// What reset() sees: its continuous state is the block's to set.
class ResetContext : public Context {
 public:
  Vector continuous_state() const { return vector(BF_CONTINUOUS_STATE); }

 private:
  friend struct detail::Thunks;
  using Context::Context;
};

// A block's partial derivatives (block.h's BlockJacobian): each entry goes to blockflow.
class BlockJacobian {
 public:
  static constexpr int kState = BF_STATE;
  void derivative_by_state(int state, int by_state, double value) {
    detail::host->add_partial(jacobian_, BF_STATE, state, BF_STATE, by_state, value);
  }
  void derivative_by_input(int state, int input, int element, double value) {
    detail::host->add_partial(jacobian_, BF_STATE, state, input, element, value);
  }
  void output_by_state(int output, int element, int by_state, double value) {
    detail::host->add_partial(jacobian_, output, element, BF_STATE, by_state, value);
  }
  void output_by_input(int output, int element, int input, int input_element, double value) {
    detail::host->add_partial(jacobian_, output, element, input, input_element, value);
  }

 private:
  friend struct detail::Thunks;
  explicit BlockJacobian(bf_jacobian* jacobian) : jacobian_(jacobian) {}
  bf_jacobian* jacobian_;
};

// What configure() sees and declares (block.h's Configuration).
class Configuration {
 public:
  int input_width(int port) const { return detail::host->input_width(configuration_, port); }
  int output_width(int port) const { return detail::host->output_width(configuration_, port); }
  int input_count() const { return detail::host->input_count(configuration_); }
  int output_count() const { return detail::host->output_count(configuration_); }

  void set_continuous_state_size(int n) { set(BF_CONTINUOUS_STATE_SIZE, n, continuous_size_); }
  void set_discrete_state_size(int n) { set(BF_DISCRETE_STATE_SIZE, n, discrete_size_); }
  void set_mode_count(int n) { set(BF_MODE_COUNT, n, mode_count_); }
  void set_scratch_size(int n) { set(BF_SCRATCH_SIZE, n, scratch_size_); }
  void set_zero_crossing_count(int n) { set(BF_ZERO_CROSSING_COUNT, n, zero_crossing_count_); }
  void set_updated_at_major_steps() {
    detail::host->set_flag(configuration_, BF_UPDATED_AT_MAJOR_STEPS);
  }
  void set_resets_state() { detail::host->set_flag(configuration_, BF_RESETS_STATE); }
  void set_supplies_jacobian() { detail::host->set_flag(configuration_, BF_SUPPLIES_JACOBIAN); }
  int continuous_state_size() const { return continuous_size_; }
  int discrete_state_size() const { return discrete_size_; }
  int mode_count() const { return mode_count_; }
  int scratch_size() const { return scratch_size_; }
  int zero_crossing_count() const { return zero_crossing_count_; }

 private:
  friend struct detail::Thunks;
  friend class Block;
  explicit Configuration(bf_configuration* configuration) : configuration_(configuration) {}
  void set(int size, int n, int& kept) {
    detail::host->set_size(configuration_, size, n);
    kept = n;
  }
  bf_configuration* configuration_;
  int continuous_size_ = 0, discrete_size_ = 0, mode_count_ = 0, scratch_size_ = 0,
      zero_crossing_count_ = 0;
};

// A block: what the built-in ones derive from (block.h documents each method).
class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  const std::vector<PortDeclaration>& inputs() const { return inputs_; }
  const std::vector<PortDeclaration>& outputs() const { return outputs_; }

  // Default: each output declared inherited as wide as the widest known input, or 1.
  virtual void infer_output_widths(std::span<const int> inputs, std::span<int> outputs) const {
    int widest = inputs.empty() ? 1 : kInheritedWidth;
    for (int w : inputs) widest = w > widest ? w : widest;
    for (std::size_t i = 0; i < outputs.size() && i < outputs_.size(); ++i) {
      if (outputs_[i].width == kInheritedWidth) outputs[i] = widest;
    }
  }
  // Default: every input as wide as output 0, or scalar.
  virtual void configure(Configuration& config) {
    if (detail::host->default_configure(config.configuration_) != BF_OK) throw detail::HostSaid{};
  }
  virtual void initialize(InitialContext&) const {}
  virtual void output(Context& context) const = 0;
  virtual void update(Context&) const {}
  virtual void derivatives(Context&) const {}
  virtual void zero_crossings(Context&, std::span<double> /*g*/) const {}
  virtual bool reset(ResetContext&) const { return false; }
  virtual bool jacobian(const Context&, BlockJacobian&) const { return false; }

 protected:
  Block() : setup_(detail::current_setup) {
    if (setup_ == nullptr) throw std::logic_error("a block is made by its type's factory only");
  }
  int declare_input(std::string name, int width = kInheritedWidth,
                    Feedthrough feedthrough = Feedthrough::kDirect) {
    const int port = declared(detail::host->declare_input(setup(), name.c_str(), width,
                                                          feedthrough == Feedthrough::kDirect));
    inputs_.push_back({std::move(name), width, feedthrough});
    return port;
  }
  int declare_output(std::string name, int width = kInheritedWidth,
                     DependsOn depends_on = DependsOn::direct_inputs()) {
    const std::vector<int>& on = depends_on.indices();
    const int port = declared(detail::host->declare_output(
        setup(), name.c_str(), width, on.data(),
        depends_on.on_direct_inputs() ? BF_DIRECT_INPUTS : static_cast<int>(on.size())));
    outputs_.push_back({std::move(name), width, Feedthrough::kDirect});
    return port;
  }
  int declare_state_output(std::string name, int first_state, int width = kInheritedWidth) {
    const int port =
        declared(detail::host->declare_state_output(setup(), name.c_str(), first_state, width));
    outputs_.push_back({std::move(name), width, Feedthrough::kDirect});
    return port;
  }
  int declare_algebraic_output(std::string name, int residual, int width = kInheritedWidth) {
    const int port =
        declared(detail::host->declare_algebraic_output(setup(), name.c_str(), residual, width));
    outputs_.push_back({std::move(name), width, Feedthrough::kDirect});
    return port;
  }
  void declare_sample_time(SampleTime t) {
    const int kind = t.kind() == SampleTime::Kind::kContinuous ? BF_CONTINUOUS
                     : t.kind() == SampleTime::Kind::kDiscrete ? BF_DISCRETE
                     : t.kind() == SampleTime::Kind::kConstant ? BF_CONSTANT
                                                               : BF_INHERITED;
    if (detail::host->declare_sample_time(setup(), kind, t.period(), t.offset()) != BF_OK) {
      throw detail::HostSaid{};
    }
  }

 private:
  friend struct detail::Thunks;
  bf_setup* setup() const {
    if (setup_ == nullptr) throw std::logic_error("ports are declared by the constructor only");
    return setup_;
  }
  static int declared(int port) {
    if (port < 0) throw detail::HostSaid{};
    return port;
  }
  bf_setup* setup_;  // during the constructor's call only
  std::vector<PortDeclaration> inputs_, outputs_;
};

struct BlockType {
  using Factory = std::function<std::unique_ptr<Block>(const ParameterValues&)>;

  std::string name;     // the XML `type` attribute
  std::string summary;  // one line
  std::vector<ParameterSpec> parameters;
  std::vector<PortDoc> inputs;  // the spec sheet shown by `blockflow blocks`
  std::vector<PortDoc> outputs;
  Factory factory;  // throws BlockError on bad parameter values
  // Where its output or slope switches ("u - lower, u - upper"); empty when none.
  std::string zero_crossings = {};
};

// The plugin's block types, and the C descriptors blockflow reads them through.
class BlockRegistry {
 public:
  // Throws std::invalid_argument when the name is taken.
  void add(BlockType type);
  int size() const { return static_cast<int>(entries_.size()); }
  const bf_block_type* descriptor(int index) const {
    return index >= 0 && index < size() ? &entries_[static_cast<std::size_t>(index)]->descriptor
                                        : nullptr;
  }

 private:
  struct Entry {
    BlockType type;
    std::vector<bf_parameter_spec> parameters;
    std::vector<bf_port_doc> inputs, outputs;
    bf_block_type descriptor{};
  };
  std::vector<std::unique_ptr<Entry>> entries_;  // each at a fixed address
};

using RegisterBlocks = void (*)(BlockRegistry& registry);

namespace detail {

// The C functions of every C++ block type: each calls the Block's method inside guarded().
struct Thunks {
  static int create(const bf_host* h, const bf_block_type* type, bf_setup* setup, void** out) {
    (void)h;  // the same as open()'s
    const BlockType& block_type = *static_cast<const BlockType*>(type->data);
    try {
      bf_setup* const outer = current_setup;
      current_setup = setup;
      struct Restore {
        bf_setup* outer;
        ~Restore() { current_setup = outer; }
      } restore{outer};
      std::unique_ptr<Block> block = block_type.factory(ParameterValues(setup));
      if (block == nullptr) throw std::runtime_error("the factory made no block");
      block->setup_ = nullptr;
      *out = block.release();
      return BF_OK;
    } catch (const BlockError& e) {  // may name the parameter whose attribute is at fault
      host->parameter_error(setup, e.parameter().empty() ? nullptr : e.parameter().c_str(),
                            e.what());
      return BF_ERROR;
    } catch (...) {
      return guarded(setup, [] { throw; });  // the rest, as every thunk's
    }
  }
  static void destroy(void* block) { delete static_cast<Block*>(block); }
  static const Block& of(const void* block) { return *static_cast<const Block*>(block); }

  static int output(const void* block, bf_context* c) {
    return guarded(c, [&] {
      Context context(c);
      of(block).output(context);
    });
  }
  static int infer_output_widths(const void* block, bf_configuration* call, const int* inputs,
                                 int input_count, int* outputs, int output_count) {
    return guarded(call, [&] {
      of(block).infer_output_widths(
          std::span<const int>(inputs, static_cast<std::size_t>(input_count)),
          std::span<int>(outputs, static_cast<std::size_t>(output_count)));
    });
  }
  static int configure(void* block, bf_configuration* c) {
    return guarded(c, [&] {
      Configuration config(c);
      static_cast<Block*>(block)->configure(config);
    });
  }
  static int initialize(const void* block, bf_context* c) {
    return guarded(c, [&] {
      InitialContext context(c);
      of(block).initialize(context);
    });
  }
  static int update(const void* block, bf_context* c) {
    return guarded(c, [&] {
      Context context(c);
      of(block).update(context);
    });
  }
  static int derivatives(const void* block, bf_context* c) {
    return guarded(c, [&] {
      Context context(c);
      of(block).derivatives(context);
    });
  }
  static int zero_crossings(const void* block, bf_context* c, double* g, int count) {
    return guarded(c, [&] {
      Context context(c);
      of(block).zero_crossings(context, std::span<double>(g, static_cast<std::size_t>(count)));
    });
  }
  static int reset(const void* block, bf_context* c, int* changed) {
    return guarded(c, [&] {
      ResetContext context(c);
      *changed = of(block).reset(context) ? 1 : 0;
    });
  }
  static int jacobian(const void* block, bf_context* c, bf_jacobian* j, int* given) {
    return guarded(c, [&] {
      const Context context(c);
      BlockJacobian partials(j);
      *given = of(block).jacobian(context, partials) ? 1 : 0;
    });
  }
};

inline const bf_block_vtable vtable = {
    sizeof(bf_block_vtable),     Thunks::create,         Thunks::destroy,    Thunks::output,
    Thunks::infer_output_widths, Thunks::configure,      Thunks::initialize, Thunks::update,
    Thunks::derivatives,         Thunks::zero_crossings, Thunks::reset,      Thunks::jacobian,
};

// The plugin's one registry, filled by its registration in open() (which blockflow calls
// once per process).
struct Library {
  RegisterBlocks registration = nullptr;
  BlockRegistry registry;
};
inline Library library;

inline int open(const bf_host* h, bf_registration* call) {
  host = h;
  std::string why;
  try {
    library.registration(library.registry);
    return BF_OK;
  } catch (const std::exception& e) {
    why = e.what();
  } catch (...) {
    why = "an exception that is not a std::exception";
  }
  host->error(call, why.c_str());
  return BF_EXCEPTION;
}

inline const bf_plugin* describe(const char* name, RegisterBlocks registration) {
  library.registration = registration;
  static const bf_plugin plugin = {
      BF_ABI_VERSION,
      sizeof(bf_plugin),
      name,
      nullptr,
      open,
      [] { return library.registry.size(); },
      [](int index) { return library.registry.descriptor(index); },
  };
  return &plugin;
}

}  // namespace detail

inline void BlockRegistry::add(BlockType type) {
  for (const auto& e : entries_) {
    if (e->type.name == type.name) {
      throw std::invalid_argument("block type '" + type.name + "' is already registered");
    }
  }
  auto entry = std::make_unique<Entry>();
  entry->type = std::move(type);
  const BlockType& t = entry->type;
  for (const ParameterSpec& p : t.parameters) {
    entry->parameters.push_back({p.name.c_str(), static_cast<int>(p.kind),
                                 p.default_value ? p.default_value->c_str() : nullptr,
                                 p.doc.c_str()});
  }
  for (const PortDoc& d : t.inputs) entry->inputs.push_back({d.name.c_str(), d.doc.c_str()});
  for (const PortDoc& d : t.outputs) entry->outputs.push_back({d.name.c_str(), d.doc.c_str()});
  bf_block_type& c = entry->descriptor;
  c.struct_size = sizeof c;
  c.name = t.name.c_str();
  c.summary = t.summary.c_str();
  c.zero_crossings = t.zero_crossings.empty() ? nullptr : t.zero_crossings.c_str();
  c.parameter_count = static_cast<int>(entry->parameters.size());
  c.parameters = entry->parameters.data();
  c.input_count = static_cast<int>(entry->inputs.size());
  c.inputs = entry->inputs.data();
  c.output_count = static_cast<int>(entry->outputs.size());
  c.outputs = entry->outputs.data();
  c.vtable = &detail::vtable;
  c.data = const_cast<BlockType*>(&entry->type);
  entries_.push_back(std::move(entry));
}

}  // namespace BLOCKFLOW_PLUGIN_LAYER
}  // namespace blockflow

// Defines the entry point of a plugin called NAME (a string literal: what diagrams name in
// <requires plugin="NAME"/>) whose block types REGISTER (a RegisterBlocks) adds.
#define BLOCKFLOW_PLUGIN(NAME, REGISTER)                                \
  extern "C" BF_PLUGIN_EXPORT const bf_plugin* blockflow_plugin(void) { \
    return ::blockflow::plugin_v1::detail::describe(NAME, REGISTER);    \
  }
