#include "plugin_host.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <type_traits>
#include <vector>

#include "block_failed.h"
#include "blockflow/error.h"
#include "blockflow/plugin_loader.h"

namespace blockflow::detail {
namespace {

class PluginBlock;

// What every handle given to a plugin starts with: what the plugin said of the call.
struct CallRecord {
  std::string message;
  std::string parameter;  // the attribute a create() error points at, if any
  bool said = false;

  // NULL or "" says nothing. Never throws: it is called from the plugin's C frames.
  void say(const char* text) noexcept {
    if (text == nullptr || *text == '\0') return;
    try {
      message = text;
    } catch (...) {
      message.clear();  // out of memory: the host's own words will do
      return;
    }
    said = true;
    parameter.clear();
  }
  void say(const std::string& text) noexcept { say(text.c_str()); }
};

// A block type as the host keeps it: the plugin's vtable copied (the part of it this
// version knows, the rest zero), and the kinds of its parameters.
struct PluginType {
  const bf_block_type* descriptor;  // the plugin's own, handed back to create()
  bf_block_vtable vtable{};
  std::vector<std::pair<std::string, ParameterKind>> parameters;
};

}  // namespace
}  // namespace blockflow::detail

// The C handles, opaque to the plugin. Each starts with its CallRecord, which error() finds
// from the handle's address: so each is standard-layout (checked below).
struct bf_registration {
  blockflow::detail::CallRecord record;
};
struct bf_setup {
  blockflow::detail::CallRecord record;
  const blockflow::ParameterValues* values;
  const blockflow::detail::PluginType* type;
  blockflow::detail::PluginBlock* block;
};
struct bf_configuration {
  blockflow::detail::CallRecord record;
  blockflow::Configuration* configuration;  // null in infer_output_widths()
  blockflow::detail::PluginBlock* block;
  bool misused = false;  // a set_size() or set_flag() of no kind this host knows
};
struct bf_context {
  blockflow::detail::CallRecord record;
  const blockflow::Context* context;
  double* writable_state;  // in initialize() and reset() only
  bool in_derivatives;
  const blockflow::detail::PluginBlock* block;
};
struct bf_jacobian {
  blockflow::detail::CallRecord record;
  blockflow::BlockJacobian* jacobian;
  bool lost = false;  // an entry could not be kept (out of memory)
};

namespace blockflow::detail {
namespace {

static_assert(std::is_standard_layout_v<bf_registration> && std::is_standard_layout_v<bf_setup> &&
                  std::is_standard_layout_v<bf_configuration> &&
                  std::is_standard_layout_v<bf_context> && std::is_standard_layout_v<bf_jacobian>,
              "error() reads a handle's first member through the handle's address");

// A plugin's call returned `status`: nothing, or the exception that says why. Run-time
// failures name the block at the engine's level (faults.cpp: "failed at t = ..."); at
// compile time BF_ERROR is the block's verdict on its parameters or ports (BlockError),
// BF_EXCEPTION a fault in its code.
[[noreturn]] void fail(int status, const CallRecord& record, const char* function,
                       bool compile_time) {
  std::string message = record.said
                            ? record.message
                            : std::string(function) + "() returned " +
                                  (status == BF_ERROR ? std::string("BF_ERROR")
                                                      : "status " + std::to_string(status)) +
                                  " without saying why";
  if (!compile_time) throw BlockFailed(message);
  if (status == BF_EXCEPTION) throw std::runtime_error(message);
  throw BlockError(message, record.parameter);
}

inline void check(int status, const CallRecord& record, const char* function,
                  bool compile_time = false) {
  if (status != BF_OK) fail(status, record, function, compile_time);
}

class PluginBlock final : public Block {
 public:
  explicit PluginBlock(std::shared_ptr<const PluginType> type) : type_(std::move(type)) {}
  ~PluginBlock() override {
    if (instance_ != nullptr) type_->vtable.destroy(instance_);
  }
  void adopt(void* instance) { instance_ = instance; }

  // For the host's declare_* functions, during create().
  using Block::declare_algebraic_output;
  using Block::declare_input;
  using Block::declare_output;
  using Block::declare_sample_time;
  using Block::declare_state_output;

  void infer_output_widths(std::span<const int> inputs, std::span<int> outputs) const override {
    const bf_block_vtable& v = type_->vtable;
    if (v.infer_output_widths == nullptr) return Block::infer_output_widths(inputs, outputs);
    bf_configuration call{{}, nullptr, nullptr, false};  // for error() only
    check(v.infer_output_widths(instance_, &call, inputs.data(), static_cast<int>(inputs.size()),
                                outputs.data(), static_cast<int>(outputs.size())),
          call.record, "infer_output_widths", true);
  }

  void configure(Configuration& config) override {
    if (type_->vtable.configure == nullptr) return Block::configure(config);
    bf_configuration call{{}, &config, this, false};
    const int status = type_->vtable.configure(instance_, &call);
    check(call.misused ? BF_ERROR : status, call.record, "configure", true);
  }
  // The default configure(), for the host's default_configure().
  void configure_by_default(Configuration& config) { Block::configure(config); }

  void initialize(InitialContext& c) const override {
    if (type_->vtable.initialize == nullptr) return;
    bf_context call{{}, &c, c.continuous_state().data(), false, this};
    check(type_->vtable.initialize(instance_, &call), call.record, "initialize");
  }
  void output(Context& c) const override {
    bf_context call{{}, &c, nullptr, false, this};
    check(type_->vtable.output(instance_, &call), call.record, "output");
  }
  void update(Context& c) const override {
    if (type_->vtable.update == nullptr) return;
    bf_context call{{}, &c, nullptr, false, this};
    check(type_->vtable.update(instance_, &call), call.record, "update");
  }
  void derivatives(Context& c) const override {
    if (type_->vtable.derivatives == nullptr) return;
    bf_context call{{}, &c, nullptr, true, this};
    check(type_->vtable.derivatives(instance_, &call), call.record, "derivatives");
  }
  void zero_crossings(Context& c, std::span<double> g) const override {
    if (type_->vtable.zero_crossings == nullptr) return;
    bf_context call{{}, &c, nullptr, false, this};
    check(type_->vtable.zero_crossings(instance_, &call, g.data(), static_cast<int>(g.size())),
          call.record, "zero_crossings");
  }
  bool reset(ResetContext& c) const override {
    if (type_->vtable.reset == nullptr) return false;
    bf_context call{{}, &c, c.continuous_state().data(), false, this};
    int changed = 0;
    check(type_->vtable.reset(instance_, &call, &changed), call.record, "reset");
    return changed != 0;
  }
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override {
    if (type_->vtable.jacobian == nullptr) return false;
    bf_context call{{}, &c, nullptr, false, this};
    bf_jacobian partials{{}, &jacobian, false};
    int given = 0;
    check(type_->vtable.jacobian(instance_, &call, &partials, &given), call.record, "jacobian");
    if (partials.lost) fail(BF_ERROR, partials.record, "jacobian", false);
    return given != 0;
  }

 private:
  std::shared_ptr<const PluginType> type_;
  void* instance_ = nullptr;
};

// --- The host's functions. None throws: a failure is recorded in the call's record. -----

CallRecord& record_of(const void* call) {
  // Every handle is standard-layout with its record first (see above).
  return *static_cast<CallRecord*>(const_cast<void*>(call));
}

void host_error(const void* call, const char* message) noexcept {
  if (call != nullptr) record_of(call).say(message);
}

// Runs `body`, recording why if it throws (a refused declaration, or out of memory): a host
// function returns to the plugin's C frames, never unwinds into them. Whether it ran.
template <typename Body>
bool recorded(CallRecord& record, Body&& body) noexcept {
  try {
    body();
    return true;
  } catch (const std::exception& e) {
    record.say(e.what());
  } catch (...) {
    record.say("an exception that is not a std::exception");
  }
  return false;
}

// A declaration: the port's index, or -1 after recording why.
template <typename Declare>
int declaring(bf_setup* setup, Declare declare) noexcept {
  int port = -1;
  recorded(setup->record, [&] { port = declare(); });
  return port;
}

int host_parameter(const bf_setup* setup, const char* name, bf_parameter_value* value) noexcept {
  const auto& specs = setup->type->parameters;
  const auto spec = std::find_if(specs.begin(), specs.end(),
                                 [&](const auto& s) { return name != nullptr && s.first == name; });
  if (spec == specs.end() || value == nullptr) {
    CallRecord& record = const_cast<bf_setup*>(setup)->record;
    recorded(record, [&] {
      record.say("parameter(\"" + std::string(name != nullptr ? name : "(null)") +
                 "\"): the block type declares no such parameter");
    });
    return BF_ERROR;
  }
  bf_parameter_value v{};
  v.struct_size = sizeof v;
  v.kind = static_cast<int>(spec->second);
  v.text = setup->values->text(spec->first).c_str();
  if (spec->second != ParameterKind::kText) {
    const Eigen::MatrixXd& numbers = setup->values->matrix(spec->first);
    v.rows = static_cast<int>(numbers.rows());
    v.cols = static_cast<int>(numbers.cols());
    v.numbers = numbers.data();
    v.has_rows = setup->values->has_rows(spec->first) ? 1 : 0;
  }
  // A caller of an older minor version has a smaller struct: fill what it has.
  const std::size_t size = std::min<std::size_t>(value->struct_size, sizeof v);
  std::memcpy(value, &v, size);
  value->struct_size = static_cast<std::uint32_t>(size);
  return BF_OK;
}

const char* host_diagram_file(const bf_setup* setup, int* line) noexcept {
  const SourceLocation& where = setup->values->where();
  if (line != nullptr) *line = where.line;
  return where.file.empty() ? nullptr : where.file.c_str();
}

void host_parameter_error(const bf_setup* setup, const char* parameter,
                          const char* message) noexcept {
  CallRecord& record = const_cast<bf_setup*>(setup)->record;
  record.say(message);
  recorded(record, [&] { record.parameter = parameter != nullptr ? parameter : ""; });
}

std::string name_of(const char* name) {
  return name != nullptr ? name : "";
}

int host_declare_input(bf_setup* setup, const char* name, int width,
                       int direct_feedthrough) noexcept {
  return declaring(setup, [&] {
    return setup->block->declare_input(
        name_of(name), width, direct_feedthrough ? Feedthrough::kDirect : Feedthrough::kNone);
  });
}

int host_declare_output(bf_setup* setup, const char* name, int width, const int* depends_on,
                        int depends_on_count) noexcept {
  return declaring(setup, [&] {
    if (depends_on_count == BF_DIRECT_INPUTS) {
      return setup->block->declare_output(name_of(name), width);
    }
    if (depends_on_count < 0 || depends_on_count > kMaxPorts ||
        (depends_on_count > 0 && depends_on == nullptr)) {
      throw BlockError("declare_output('" + name_of(name) + "'): depends_on_count is " +
                       std::to_string(depends_on_count) +
                       (depends_on == nullptr ? " with depends_on NULL" : ""));
    }
    const int* end = depends_on_count > 0 ? depends_on + depends_on_count : depends_on;
    return setup->block->declare_output(name_of(name), width,
                                        DependsOn::inputs(std::vector<int>(depends_on, end)));
  });
}

int host_declare_state_output(bf_setup* setup, const char* name, int first_state,
                              int width) noexcept {
  return declaring(
      setup, [&] { return setup->block->declare_state_output(name_of(name), first_state, width); });
}

int host_declare_algebraic_output(bf_setup* setup, const char* name, int residual,
                                  int width) noexcept {
  return declaring(setup, [&] {
    return setup->block->declare_algebraic_output(name_of(name), residual, width);
  });
}

int host_declare_sample_time(bf_setup* setup, int kind, double period, double offset) noexcept {
  const int status = declaring(setup, [&] {
    switch (kind) {
      case BF_CONTINUOUS:
        setup->block->declare_sample_time(SampleTime::continuous());
        break;
      case BF_DISCRETE:
        setup->block->declare_sample_time(SampleTime::discrete(period, offset));
        break;
      case BF_INHERITED:
        setup->block->declare_sample_time(SampleTime::inherited());
        break;
      case BF_CONSTANT:
        setup->block->declare_sample_time(SampleTime::constant());
        break;
      default:
        throw BlockError("declare_sample_time: no sample time kind " + std::to_string(kind));
    }
    return 0;
  });
  return status == 0 ? BF_OK : BF_ERROR;
}

int host_input_count(const bf_configuration* c) noexcept {
  return c->configuration != nullptr ? c->configuration->input_count() : 0;
}
int host_output_count(const bf_configuration* c) noexcept {
  return c->configuration != nullptr ? c->configuration->output_count() : 0;
}
int host_input_width(const bf_configuration* c, int port) noexcept {
  return port >= 0 && port < host_input_count(c) ? c->configuration->input_width(port) : 0;
}
int host_output_width(const bf_configuration* c, int port) noexcept {
  return port >= 0 && port < host_output_count(c) ? c->configuration->output_width(port) : 0;
}

void host_set_size(bf_configuration* c, int size, int n) noexcept {
  Configuration* config = c->configuration;
  if (config == nullptr) return;
  switch (size) {
    case BF_CONTINUOUS_STATE_SIZE:
      config->set_continuous_state_size(n);
      break;
    case BF_DISCRETE_STATE_SIZE:
      config->set_discrete_state_size(n);
      break;
    case BF_MODE_COUNT:
      config->set_mode_count(n);
      break;
    case BF_SCRATCH_SIZE:
      config->set_scratch_size(n);
      break;
    case BF_ZERO_CROSSING_COUNT:
      config->set_zero_crossing_count(n);
      break;
    default:
      recorded(c->record,
               [&] { c->record.say("set_size(" + std::to_string(size) + ", ...): no such size"); });
      c->misused = true;
  }
}

void host_set_flag(bf_configuration* c, int flag) noexcept {
  Configuration* config = c->configuration;
  if (config == nullptr) return;
  switch (flag) {
    case BF_UPDATED_AT_MAJOR_STEPS:
      config->set_updated_at_major_steps();
      break;
    case BF_RESETS_STATE:
      config->set_resets_state();
      break;
    case BF_SUPPLIES_JACOBIAN:
      config->set_supplies_jacobian();
      break;
    default:
      recorded(c->record,
               [&] { c->record.say("set_flag(" + std::to_string(flag) + "): no such flag"); });
      c->misused = true;
  }
}

int host_default_configure(bf_configuration* c) noexcept {
  if (c->configuration == nullptr) {
    c->record.say("default_configure() is for configure() only");
    return BF_ERROR;
  }
  return recorded(c->record, [&] { c->block->configure_by_default(*c->configuration); }) ? BF_OK
                                                                                         : BF_ERROR;
}

double host_time(const bf_context* c) noexcept {
  return c->context->time();
}

int host_flags(const bf_context* c) noexcept {
  const Context& context = *c->context;
  return (context.major_step() ? BF_MAJOR_STEP : 0) | (context.hold_mode() ? BF_HOLD_MODE : 0) |
         (context.after_crossing() ? BF_AFTER_CROSSING : 0);
}

const double* host_input(const bf_context* c, int port, int* width) noexcept {
  if (port < 0 || static_cast<std::size_t>(port) >= c->block->inputs().size()) {
    if (width != nullptr) *width = 0;
    return nullptr;
  }
  const auto values = c->context->input(port);
  if (width != nullptr) *width = static_cast<int>(values.size());
  return values.data();
}

double* host_output(const bf_context* c, int port, int* width) noexcept {
  if (port < 0 || static_cast<std::size_t>(port) >= c->block->outputs().size()) {
    if (width != nullptr) *width = 0;
    return nullptr;
  }
  auto values = c->context->output(port);
  if (width != nullptr) *width = static_cast<int>(values.size());
  return values.data();
}

const double* host_continuous_state(const bf_context* c, int* size) noexcept {
  const auto x = c->context->continuous_state();
  if (size != nullptr) *size = static_cast<int>(x.size());
  return x.data();
}

double* host_vector(const bf_context* c, int which, int* size) noexcept {
  const Context& context = *c->context;
  struct Slice {
    double* data = nullptr;
    Eigen::Index size = 0;
  } slice;
  const auto of = [](Context::Vector v) { return Slice{v.data(), v.size()}; };
  switch (which) {
    case BF_CONTINUOUS_STATE:
      if (c->writable_state != nullptr) {
        slice = {c->writable_state, context.continuous_state().size()};
      }
      break;
    case BF_DERIVATIVES:
      if (c->in_derivatives) slice = of(context.derivatives());
      break;
    case BF_DISCRETE_STATE:
      slice = of(context.discrete_state());
      break;
    case BF_MODES:
      slice = of(context.modes());
      break;
    case BF_SCRATCH:
      slice = of(context.scratch());
      break;
    default:
      break;
  }
  if (size != nullptr) *size = slice.data != nullptr ? static_cast<int>(slice.size) : 0;
  return slice.data;
}

void host_stop_run(const bf_context* c) noexcept {
  c->context->stop_run();
}

void host_add_partial(bf_jacobian* j, int of_port, int of_element, int by_port, int by_element,
                      double value) noexcept {
  BlockJacobian& jacobian = *j->jacobian;
  // The engine checks every entry's range against the block's ports and states.
  j->lost |= !recorded(j->record, [&] {
    if (of_port == BF_STATE && by_port == BF_STATE) {
      jacobian.derivative_by_state(of_element, by_element, value);
    } else if (of_port == BF_STATE) {
      jacobian.derivative_by_input(of_element, by_port, by_element, value);
    } else if (by_port == BF_STATE) {
      jacobian.output_by_state(of_port, of_element, by_element, value);
    } else {
      jacobian.output_by_input(of_port, of_element, by_port, by_element, value);
    }
  });
}

const bf_host kHost = {
    BF_ABI_VERSION,
    sizeof(bf_host),
    host_error,
    host_parameter,
    host_diagram_file,
    host_parameter_error,
    host_declare_input,
    host_declare_output,
    host_declare_state_output,
    host_declare_algebraic_output,
    host_declare_sample_time,
    host_input_count,
    host_output_count,
    host_input_width,
    host_output_width,
    host_set_size,
    host_set_flag,
    host_default_configure,
    host_time,
    host_flags,
    host_input,
    host_output,
    host_continuous_state,
    host_vector,
    host_stop_run,
    host_add_partial,
};

// --- Reading a plugin's descriptors -------------------------------------------------------

[[noreturn]] void refuse(const std::string& message) {
  throw std::runtime_error(message);
}

// The plugin's struct of `size` bytes, of which this host reads what it knows: a larger one
// (a newer minor version) is cut, a smaller one (an older minor) ends in zeros. The fields
// up to `required_end` must be there.
template <typename Struct>
Struct known_part(const Struct* theirs, std::size_t required_end, const std::string& what) {
  Struct ours{};
  const std::size_t size = theirs->struct_size;
  if (size < required_end) {
    refuse(what + " is " + std::to_string(size) + " bytes, too small for plugin ABI " +
           std::to_string(BF_ABI_MAJOR) + " (at least " + std::to_string(required_end) + ")");
  }
  std::memcpy(&ours, theirs, std::min(size, sizeof ours));
  ours.struct_size = static_cast<std::uint32_t>(sizeof ours);
  return ours;
}

std::string text_of(const char* text) {
  return text != nullptr ? text : "";
}

BlockType type_of(const bf_block_type* theirs, int index) {
  if (theirs == nullptr) refuse("type(" + std::to_string(index) + ") returned NULL");
  const bf_block_type t = known_part(theirs, offsetof(bf_block_type, vtable) + sizeof(void*),
                                     "block type " + std::to_string(index) + "'s descriptor");
  const std::string name = text_of(t.name);
  if (name.empty()) refuse("block type " + std::to_string(index) + " has no name");
  const std::string of = "block type '" + name + "'";
  if (t.vtable == nullptr) refuse(of + " has no vtable");
  auto type = std::make_shared<PluginType>();
  type->descriptor = theirs;
  type->vtable =
      known_part(t.vtable, offsetof(bf_block_vtable, output) + sizeof(void*), of + "'s vtable");
  const bf_block_vtable& v = type->vtable;
  for (const auto& [function, present] :
       {std::pair{"create", v.create != nullptr}, std::pair{"destroy", v.destroy != nullptr},
        std::pair{"output", v.output != nullptr}}) {
    if (!present) refuse(of + " has no " + function + "() (a required function is NULL)");
  }

  auto counted = [&](int count, const void* array, const char* what) {
    if (count < 0 || count > kMaxPorts)
      refuse(of + " declares " + std::to_string(count) + " " + what);
    if (count > 0 && array == nullptr) {
      refuse(of + " declares " + std::to_string(count) + " " + what + " but gives them as NULL");
    }
    return static_cast<std::size_t>(count);
  };
  BlockType result;
  result.name = name;
  result.summary = text_of(t.summary);
  result.zero_crossings = text_of(t.zero_crossings);
  for (std::size_t i = 0; i < counted(t.parameter_count, t.parameters, "parameters"); ++i) {
    const bf_parameter_spec& p = t.parameters[i];
    if (p.name == nullptr || *p.name == '\0') {
      refuse(of + ": parameter " + std::to_string(i) + " has no name");
    }
    if (p.kind < BF_SCALAR || p.kind > BF_TEXT) {
      refuse(of + ": parameter '" + p.name + "' has no kind " + std::to_string(p.kind));
    }
    static_assert(static_cast<int>(ParameterKind::kText) == BF_TEXT &&
                  static_cast<int>(ParameterKind::kScalar) == BF_SCALAR);
    const auto kind = static_cast<ParameterKind>(p.kind);
    ParameterSpec spec{p.name, kind, std::nullopt, text_of(p.doc)};
    if (p.default_value != nullptr) spec.default_value = p.default_value;
    result.parameters.push_back(std::move(spec));
    type->parameters.emplace_back(p.name, kind);
  }
  auto ports = [&](int count, const bf_port_doc* docs, const char* what) {
    std::vector<PortDoc> list;
    for (std::size_t i = 0; i < counted(count, docs, what); ++i) {
      list.push_back({text_of(docs[i].name), text_of(docs[i].doc)});
    }
    return list;
  };
  result.inputs = ports(t.input_count, t.inputs, "inputs");
  result.outputs = ports(t.output_count, t.outputs, "outputs");
  result.factory = [type = std::shared_ptr<const PluginType>(type)](
                       const ParameterValues& values) -> std::unique_ptr<Block> {
    auto block = std::make_unique<PluginBlock>(type);
    bf_setup setup{{}, &values, type.get(), block.get()};
    void* instance = nullptr;
    const int status = type->vtable.create(&kHost, type->descriptor, &setup, &instance);
    if (status != BF_OK) {
      if (instance != nullptr) type->vtable.destroy(instance);
      fail(status, setup.record, "create", true);
    }
    block->adopt(instance);  // NULL: a block with nothing of its own to keep
    return block;
  };
  return result;
}

// What a plugin's open() returned: it is called once per process, however many registries
// load the plugin (from whichever thread is first).
struct Opened {
  int status = BF_OK;
  std::string message;
};

const Opened& open_once(const bf_plugin& theirs, const bf_plugin& plugin) {
  static std::mutex mutex;
  static std::map<const bf_plugin*, Opened> opened;  // by the plugin's own descriptor
  const std::lock_guard lock(mutex);
  const auto [it, first] = opened.try_emplace(&theirs);
  if (first) {
    bf_registration call{};
    it->second.status = plugin.open(&kHost, &call);
    if (call.record.said) it->second.message = call.record.message;
  }
  return it->second;
}

}  // namespace

void register_plugin(BlockRegistry& registry, const BlockOrigin& origin, const bf_plugin& theirs) {
  // Only what every version has (abi_version, struct_size) is read before the version is
  // known to be ours.
  if (BF_ABI_MAJOR_OF(theirs.abi_version) != BF_ABI_MAJOR) {
    throw DiagramError({origin.file, 0},
                       "the plugin was built for plugin ABI " +
                           std::to_string(BF_ABI_MAJOR_OF(theirs.abi_version)) + "." +
                           std::to_string(BF_ABI_MINOR_OF(theirs.abi_version)) +
                           "; this blockflow loads " + std::to_string(BF_ABI_MAJOR) +
                           ".x (rebuild the plugin against this blockflow's "
                           "blockflow/plugin_abi.h)");
  }
  bf_plugin plugin{};
  try {
    plugin = known_part(&theirs, offsetof(bf_plugin, type) + sizeof(void*), "the descriptor");
  } catch (const std::exception& e) {
    throw DiagramError({origin.file, 0}, e.what());
  }
  BlockOrigin named = origin;
  named.name = text_of(plugin.name);
  if (named.name.empty()) throw DiagramError({origin.file, 0}, "the plugin has an empty name");
  register_blocks(registry, named, [&](BlockRegistry& staged) {
    if (plugin.open != nullptr) {
      const Opened& opened = open_once(theirs, plugin);
      if (opened.status != BF_OK) {
        refuse(!opened.message.empty() ? opened.message
                                       : "open() returned status " + std::to_string(opened.status));
      }
    }
    if (plugin.type_count == nullptr || plugin.type == nullptr) {
      refuse("the descriptor has no type_count() or type()");
    }
    const int count = plugin.type_count();
    if (count < 0) refuse("type_count() returned " + std::to_string(count));
    for (int i = 0; i < count; ++i) staged.add(type_of(plugin.type(i), i));
  });
}

}  // namespace blockflow::detail
