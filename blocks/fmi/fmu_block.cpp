#include "fmi/fmu_block.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "blockflow/error.h"
#include "from_file.h"  // resolve_data_path

namespace blockflow::blocks {

using fmi::InterfaceKind;
using fmi::ModelDescription;
using fmi::Variable;

namespace {

constexpr int kMaxEventIterations = 1000;  // fmi2NewDiscreteStates calls at one event

// A time in a message: its shortest exact digits.
std::string time_text(double t) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, t).ptr);
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  std::istringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto first = name.find_first_not_of(" \t\n");
    if (first == std::string::npos) continue;
    names.push_back(name.substr(first, name.find_last_not_of(" \t\n") - first + 1));
  }
  return names;
}

// The variables of that causality that become ports: those named (in that order), or every
// number variable of it.
std::vector<int> port_variables(const ModelDescription& m, const std::string& causality,
                                const std::string& chosen, const char* parameter) {
  std::vector<int> ports;
  if (chosen.empty()) {
    for (std::size_t i = 0; i < m.variables.size(); ++i) {
      const Variable& v = m.variables[i];
      if (v.causality == causality && fmi::is_number(v.type)) ports.push_back(static_cast<int>(i));
    }
    return ports;
  }
  for (const std::string& name : split_names(chosen)) {
    const int i = m.find(name);
    if (i < 0 || m.variables[i].causality != causality) {
      std::string known;
      for (const Variable& v : m.variables) {
        if (v.causality == causality) known += (known.empty() ? "" : ", ") + v.name;
      }
      throw BlockError("the FMU has no " + causality + " variable '" + name + "' (its " +
                           causality + "s: " + (known.empty() ? "none" : known) + ")",
                       parameter);
    }
    const Variable& v = m.variables[i];
    if (!fmi::is_number(v.type)) {
      throw BlockError(causality + " '" + name + "' is a " + fmi::type_name(v.type, m.version) +
                           ": a signal is numbers (Real, Integer and Boolean variables are)",
                       parameter);
    }
    if (std::find(ports.begin(), ports.end(), i) != ports.end()) {
      throw BlockError(causality + " '" + name + "' is named twice", parameter);
    }
    ports.push_back(i);
  }
  return ports;
}

// The variable a <set> names: a parameter (fixed or tunable) of numbers, as many as given.
int settable_variable(const ModelDescription& m, const std::string& name, long given) {
  const int i = m.find(name);
  if (i < 0 || m.variables[i].causality != "parameter") {
    std::string known;
    for (const Variable& v : m.variables) {
      if (v.causality == "parameter") known += (known.empty() ? "" : ", ") + v.name;
    }
    throw BlockError("the FMU has no parameter '" + name +
                     "' to set (its parameters: " + (known.empty() ? "none" : known) + ")");
  }
  const Variable& v = m.variables[i];
  if (!fmi::is_number(v.type)) {
    throw BlockError("parameter '" + name + "' is a " + fmi::type_name(v.type, m.version) +
                     ": blockflow sets numbers only");
  }
  if (v.variability == "constant") throw BlockError("parameter '" + name + "' is a constant");
  const auto elements = static_cast<long>(m.elements(v));
  if (given != elements) {
    throw BlockError("parameter '" + name + "' has " + std::to_string(elements) +
                     (elements == 1 ? " element" : " elements") + "; <set> gives " +
                     std::to_string(given));
  }
  return i;
}

}  // namespace

// The instances of each FMU file alive in the process, so that an FMU that can be
// instantiated only once per process (canBeInstantiatedOnlyOncePerProcess) refuses a second:
// a threaded sweep's other point, compiled from the same file, is one.
class LiveInstances {
 public:
  static int add(const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex());
    return counts()[path]++;
  }
  static void remove(const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex());
    if (--counts()[path] == 0) counts().erase(path);
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::map<std::string, int>& counts() {
    static std::map<std::string, int> c;
    return c;
  }
};

// An instance, and what it was last handed (so that an evaluation at the same time, state
// and inputs as the last one hands nothing again).
struct FmuBlock::Run final : RunResource {
  // Counted by make_run_resource: uncounted when it goes.
  explicit Run(std::string path) : path(std::move(path)) {}
  ~Run() override {
    instance.reset();
    LiveInstances::remove(path);
  }
  const std::string path;  // the FMU file's, as LiveInstances counts it
  std::unique_ptr<fmi::Instance> instance;
  bool initialized = false;
  double time = std::numeric_limits<double>::quiet_NaN();  // model exchange: the FMU's
  double communication_point = 0;                          // co-simulation: where the FMU is
  std::vector<double> states, inputs;
  std::vector<double> indicators;      // at the last major step
  std::vector<double> indicators_now;  // at this one
  bool next_time_defined = false;
  double next_time = 0;
  bool terminate = false;  // the FMU asked to stop
};

FmuBlock::FmuBlock(std::shared_ptr<const LoadedFmu> fmu, InterfaceKind kind, double step,
                   std::string instance_name, std::vector<int> inputs, std::vector<int> outputs,
                   std::vector<Setting> settings)
    : fmu_(std::move(fmu)),
      kind_(kind),
      step_(step),
      instance_name_(std::move(instance_name)),
      inputs_(std::move(inputs)),
      outputs_(std::move(outputs)),
      settings_(std::move(settings)) {
  const ModelDescription& m = fmu_->model;
  for (int v : inputs_) {
    declare_input(m.variables[v].name, static_cast<int>(m.elements(m.variables[v])));
  }
  for (int v : outputs_) {
    // What ModelStructure says it depends on: among the inputs, those that are ports.
    DependsOn depends = DependsOn::direct_inputs();
    for (const auto& [output, on] : m.output_dependencies) {
      if (output != v) continue;
      std::vector<int> ports;
      for (int d : on) {
        const auto p = std::find(inputs_.begin(), inputs_.end(), d);
        if (p != inputs_.end()) ports.push_back(static_cast<int>(p - inputs_.begin()));
      }
      depends = ports.empty() ? DependsOn::nothing() : DependsOn::inputs(std::move(ports));
    }
    declare_output(m.variables[v].name, static_cast<int>(m.elements(m.variables[v])), depends);
  }
  if (kind_ == InterfaceKind::kModelExchange) {
    for (const ModelDescription::State& s : m.states) {
      states_ += static_cast<int>(m.elements(m.variables[s.derivative]));
    }
    indicators_ = m.event_indicators;
    declare_sample_time(SampleTime::continuous());
  } else {
    declare_sample_time(SampleTime::discrete(step_));
  }
}

void FmuBlock::configure(Configuration& config) {
  config.set_holds_run_resource();
  if (kind_ == InterfaceKind::kModelExchange) {
    config.set_continuous_state_size(states_);
    config.set_zero_crossing_count(indicators_);
    config.set_resets_state();
    config.set_has_time_events();  // nextEventTime
  } else if (!inputs_.empty()) {
    // So that update() runs at each hit: the inputs the next doStep holds are set there,
    // after every block's outputs at the hit. In a loop through outputs that do not feed
    // through, this block's output() comes before its drivers', and reads their last
    // values. (The state is when they were set.)
    config.set_discrete_state_size(1);
  }
}

void FmuBlock::update(Context& context) const {
  Run& run = run_of(context);
  if (!run.terminate) synchronize(context, run);
  context.discrete_state()[0] = context.time();
}

std::unique_ptr<RunResource> FmuBlock::make_run_resource() const {
  const fmi::Interface& offered = kind_ == InterfaceKind::kModelExchange
                                      ? *fmu_->model.model_exchange
                                      : *fmu_->model.co_simulation;
  const int others = LiveInstances::add(fmu_->path);
  auto run = std::make_unique<Run>(fmu_->path);
  if (offered.once_per_process && others > 0) {
    throw fmi::FmiCallError("FMU " + fmu_->file +
                            " can be instantiated only once per process "
                            "(canBeInstantiatedOnlyOncePerProcess), and another run has it: "
                            "sweep it with --jobs 1");
  }
  run->instance = fmi::Instance::create(fmu_->model, fmu_->library, kind_, instance_name_,
                                        fmu_->unpacked->directory());
  return run;
}

FmuBlock::Run& FmuBlock::run_of(const Context& context) {
  return *static_cast<Run*>(context.resource());
}

void FmuBlock::initialize(InitialContext& context) const {
  Run& run = run_of(context);
  // Initialized again (an enabled subsystem's states reset): a fresh instance.
  if (run.initialized) {
    run.instance.reset();
    run.instance = fmi::Instance::create(fmu_->model, fmu_->library, kind_, instance_name_,
                                         fmu_->unpacked->directory());
    run.inputs.clear();
    run.next_time_defined = false;
    run.terminate = false;
  }
  const double t = context.time();
  // The diagram's values for its parameters, before initialization (FMI 2.0 section 3.2.3).
  for (const Setting& s : settings_) {
    run.instance->set(fmu_->model.variables[s.variable], s.values.data(), s.values.size());
  }
  run.instance->enter_initialization(t);
  run.instance->exit_initialization();
  run.initialized = true;
  run.time = t;
  run.communication_point = t;
  if (kind_ == InterfaceKind::kCoSimulation) return;
  // Model exchange leaves initialization in event mode (FMI 2.0 section 3.2.3).
  finish_event(run, t);
  run.states.assign(static_cast<std::size_t>(states_), 0.0);
  if (states_ > 0) run.instance->get_states(run.states.data(), run.states.size());
  std::copy(run.states.begin(), run.states.end(), context.continuous_state().data());
  run.indicators.assign(static_cast<std::size_t>(indicators_), 0.0);
  if (indicators_ > 0) run.instance->get_event_indicators(run.indicators.data(), indicators_);
}

void FmuBlock::synchronize(const Context& context, Run& run) const {
  if (kind_ == InterfaceKind::kModelExchange) {
    const double t = context.time();
    if (!(t == run.time)) {
      run.instance->set_time(t);
      run.time = t;
    }
    if (states_ > 0) {
      const auto x = context.continuous_state();
      if (!std::equal(run.states.begin(), run.states.end(), x.data())) {
        std::copy_n(x.data(), states_, run.states.begin());
        run.instance->set_states(run.states.data(), run.states.size());
      }
    }
  }
  std::size_t at = 0;
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const auto u = context.input(static_cast<int>(i));
    const auto n = static_cast<std::size_t>(u.size());
    if (run.inputs.size() < at + n) {
      run.inputs.resize(at + n, std::numeric_limits<double>::quiet_NaN());
    }
    if (!std::equal(u.data(), u.data() + n, run.inputs.begin() + static_cast<long>(at))) {
      std::copy_n(u.data(), n, run.inputs.begin() + static_cast<long>(at));
      run.instance->set(fmu_->model.variables[inputs_[i]], u.data(), n);
    }
    at += n;
  }
}

void FmuBlock::output(Context& context) const {
  Run& run = run_of(context);
  if (kind_ == InterfaceKind::kCoSimulation && !run.terminate) {
    // The step that reaches this hit, with the inputs of the last one (which the FMU still
    // holds): taken here, when its end is due, so that no step goes past the stop time.
    const double t = context.time();
    if (t > run.communication_point) {
      if (run.instance->do_step(run.communication_point, t - run.communication_point)) {
        run.terminate = true;
      }
      run.communication_point = t;
    }
  }
  // An FMU that has ended takes no inputs (FMI 2.0's StepFailed state): its outputs stay
  // where it stopped.
  if (!run.terminate) synchronize(context, run);
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    auto y = context.output(static_cast<int>(i));
    run.instance->get(fmu_->model.variables[outputs_[i]], y.data(),
                      static_cast<std::size_t>(y.size()));
  }
  if (run.terminate) context.stop_run();
}

void FmuBlock::derivatives(Context& context) const {
  if (states_ == 0) return;
  Run& run = run_of(context);
  synchronize(context, run);
  run.instance->get_derivatives(context.derivatives().data(), static_cast<std::size_t>(states_));
}

void FmuBlock::zero_crossings(Context& context, std::span<double> g) const {
  Run& run = run_of(context);
  synchronize(context, run);
  if (indicators_ > 0) run.instance->get_event_indicators(g.data(), indicators_);
}

double FmuBlock::next_time_event(const Context& context) const {
  const Run& run = run_of(context);
  return run.next_time_defined && !run.terminate ? run.next_time
                                                 : std::numeric_limits<double>::infinity();
}

bool FmuBlock::finish_event(Run& run, double t) const {
  bool values_changed = false;
  for (int i = 0;; ++i) {
    if (i == kMaxEventIterations) {
      throw fmi::FmiCallError("the FMU's event iteration at t = " + time_text(t) +
                              " did not end after " + std::to_string(kMaxEventIterations) +
                              " calls");
    }
    bool again = false;
    const fmi::EventUpdate update = run.instance->update_discrete_states(again);
    values_changed = values_changed || update.values_changed;
    run.next_time_defined = update.next_time_defined;
    run.next_time = update.next_time;
    if (update.terminate) {
      run.terminate = true;
      return values_changed;  // no more calls but for its outputs (FMI 2.0 section 3.2.3)
    }
    if (!again) break;
  }
  run.instance->enter_continuous_time_mode();
  return values_changed;
}

bool FmuBlock::reset(ResetContext& context) const {
  Run& run = run_of(context);
  if (run.terminate) return false;
  synchronize(context, run);
  const double t = context.time();
  bool terminate = false;
  const bool asked = run.instance->completed_integrator_step(terminate);
  // Asked to stop: the outputs again, and the run ends at this instant (Block::reset's true).
  if (terminate) {
    run.terminate = true;
    return true;
  }
  // A state event: an indicator that changed its domain, z > 0 or z <= 0, since the last
  // major step (FMI 2.0 section 3.1); a time event: its time reached.
  run.indicators_now.resize(run.indicators.size());
  if (indicators_ > 0) run.instance->get_event_indicators(run.indicators_now.data(), indicators_);
  bool state_event = false;
  for (std::size_t i = 0; i < run.indicators.size(); ++i) {
    state_event = state_event || (run.indicators[i] > 0) != (run.indicators_now[i] > 0);
  }
  const bool time_event =
      run.next_time_defined && t >= run.next_time - 1e-12 * std::max(1.0, std::abs(t));
  if (!asked && !state_event && !time_event) {
    run.indicators.swap(run.indicators_now);
    return false;
  }
  // A time event is the FMU's at its own time (FMI 2.0 section 3.2.2): the engine stepped to
  // it (next_time_event), a rounding error from it at most.
  if (time_event && !state_event && t > run.next_time) {
    run.instance->set_time(run.next_time);
    run.time = run.next_time;
  }
  run.instance->enter_event_mode();
  if (finish_event(run, t) && states_ > 0) {
    run.instance->get_states(run.states.data(), run.states.size());
    std::copy(run.states.begin(), run.states.end(), context.continuous_state().data());
  }
  if (!run.terminate && indicators_ > 0) {
    run.instance->get_event_indicators(run.indicators.data(), indicators_);
  }
  return true;
}

std::string FmuBlock::describe() const {
  const ModelDescription& m = fmu_->model;
  std::ostringstream out;
  out << "  " << fmu_->file << ": FMI " << m.fmi_version << " model '" << m.model_name << "', ";
  if (kind_ == InterfaceKind::kModelExchange) {
    out << "model exchange, " << states_ << " states, " << indicators_ << " event indicators\n";
  } else {
    out << "co-simulation every " << step_ << " s\n";
  }
  auto line = [&](const Variable& v) {
    out << "    " << v.name << "  " << fmi::type_name(v.type, m.version);
    if (m.elements(v) != 1) out << "[" << m.elements(v) << "]";
    out << " " << v.variability;
    if (!v.start.empty() || !v.start_text.empty()) out << " =";
    for (double s : v.start) out << " " << s;
    if (!v.start_text.empty()) out << " \"" << v.start_text << '"';
    if (!v.description.empty()) out << "  " << v.description;
    out << "\n";
  };
  // The ports in port order (ball.1, ball.2, ...), which `inputs` and `outputs` choose.
  auto ports = [&](const char* heading, const std::vector<int>& chosen) {
    if (chosen.empty()) return;
    out << "  " << heading << ":\n";
    for (int i : chosen) line(m.variables[i]);
  };
  auto others = [&](const char* heading, auto shown) {
    bool any = false;
    for (std::size_t i = 0; i < m.variables.size(); ++i) {
      if (!shown(static_cast<int>(i), m.variables[i])) continue;
      if (!any) out << "  " << heading << ":\n";
      any = true;
      line(m.variables[i]);
    }
  };
  auto is_port = [](const std::vector<int>& chosen, int i) {
    return std::find(chosen.begin(), chosen.end(), i) != chosen.end();
  };
  ports("inputs (ports, in order)", inputs_);
  ports("outputs (ports, in order)", outputs_);
  others("parameters (<set name=… value=…/>)",
         [](int, const Variable& v) { return v.causality == "parameter"; });
  others("not ports", [&](int i, const Variable& v) {
    return (v.causality == "input" || v.causality == "output") && !is_port(inputs_, i) &&
           !is_port(outputs_, i);
  });
  return out.str();
}

namespace {

std::unique_ptr<Block> make_fmu_block(const ParameterValues& p) {
  const std::string& file = p.text("file");
  if (file.find_first_not_of(" \t") == std::string::npos) {
    throw BlockError("file is empty: name an .fmu file", "file");
  }
  auto fmu = std::make_shared<LoadedFmu>();
  fmu->file = file;
  const std::string path = resolve_data_path(file, p.where().file);
  std::error_code ec;
  fmu->path = std::filesystem::weakly_canonical(path, ec).string();
  if (ec) fmu->path = path;
  auto fail = [&](const std::string& what) -> BlockError {
    return BlockError("FMU " + file + " " + what, "file");
  };
  try {
    fmu->unpacked = fmi::UnpackedFmu::unpack(path);
  } catch (const std::runtime_error& e) {
    throw fail(path == file ? std::string(e.what()) : "(" + path + ") " + e.what());
  }
  bool found = false;
  const std::string xml = fmu->unpacked->read("modelDescription.xml", found);
  if (!found) throw fail("has no modelDescription.xml");
  try {
    fmu->model = fmi::read_model_description(xml);
    // Every array's size now, so that a faulty <Dimension> is found here, naming the FMU.
    for (const Variable& v : fmu->model.variables) fmu->model.elements(v);
  } catch (const std::runtime_error& e) {
    throw fail(std::string("has a faulty ") + e.what());
  }
  const ModelDescription& m = fmu->model;

  std::string chosen = p.text("interface");
  if (chosen.empty()) chosen = m.co_simulation ? "cs" : "me";
  if (chosen != "me" && chosen != "cs") {
    throw BlockError("interface=\"" + chosen +
                         "\" is neither me (model exchange) nor cs "
                         "(co-simulation)",
                     "interface");
  }
  const InterfaceKind kind =
      chosen == "me" ? InterfaceKind::kModelExchange : InterfaceKind::kCoSimulation;
  const std::optional<fmi::Interface>& offered =
      kind == InterfaceKind::kModelExchange ? m.model_exchange : m.co_simulation;
  if (!m.model_exchange && !m.co_simulation) {
    throw fail(
        "offers neither model exchange nor co-simulation (scheduled execution only?), "
        "and blockflow imports those two");
  }
  if (!offered) {
    throw BlockError(
        "FMU " + file + " offers no " +
            (kind == InterfaceKind::kModelExchange ? "model exchange" : "co-simulation") +
            " (its modelDescription.xml has no <" +
            (kind == InterfaceKind::kModelExchange ? "ModelExchange" : "CoSimulation") +
            ">): choose interface=\"" + (chosen == "me" ? "cs" : "me") + "\"",
        "interface");
  }
  if (offered->needs_execution_tool) {
    throw fail("needs its tool installed to run (needsExecutionTool): blockflow cannot run it");
  }
  try {
    fmu->library = std::make_shared<fmi::FmuLibrary>(
        fmu->unpacked, fmi::platform_directory(m.version == fmi::FmiVersion::k2 ? 2 : 3),
        offered->model_identifier);
  } catch (const std::runtime_error& e) {
    throw fail(e.what());
  }

  double step = p.scalar("sample_time");
  if (kind == InterfaceKind::kModelExchange && step != -1) {
    throw BlockError(
        "sample_time is the co-simulation's communication step: in model exchange "
        "the diagram's solver takes the FMU's steps",
        "sample_time");
  }
  if (kind == InterfaceKind::kCoSimulation) {
    if (step <= 0) {
      if (!m.default_experiment.step) {
        throw BlockError(
            "co-simulation needs a communication step: give sample_time (the FMU's "
            "DefaultExperiment has no stepSize)",
            "sample_time");
      }
      step = *m.default_experiment.step;
    }
    if (!(step > 0) || !std::isfinite(step)) {
      throw BlockError("sample_time must be a positive time", "sample_time");
    }
  }
  std::vector<int> inputs = port_variables(m, "input", p.text("inputs"), "inputs");
  if (kind == InterfaceKind::kModelExchange) {
    // Such an input may change only at an event (FMI 2.0 section 3.2.3), which blockflow
    // does not make of an input's change.
    for (int i : inputs) {
      const Variable& v = m.variables[i];
      const bool real = v.type == fmi::ValueType::kFloat64 || v.type == fmi::ValueType::kFloat32;
      if (!real || v.variability == "discrete") {
        throw BlockError("input '" + v.name + "' is a discrete " +
                             fmi::type_name(v.type, m.version) +
                             ", which model exchange sets only at events: blockflow does not "
                             "yet; use interface=\"cs\", or leave it out (inputs=\"…\")",
                         "inputs");
      }
    }
  }
  std::vector<int> outputs = port_variables(m, "output", p.text("outputs"), "outputs");
  std::vector<FmuBlock::Setting> settings;
  for (const ParameterValues::Setting& s : p.settings()) {
    settings.push_back({settable_variable(m, s.name, s.values.size()),
                        std::vector<double>(s.values.data(), s.values.data() + s.values.size())});
  }
  const std::string instance_name = m.model_name;
  auto block = std::make_unique<FmuBlock>(fmu, kind, step, instance_name, std::move(inputs),
                                          std::move(outputs), std::move(settings));
  // One instance now, freed at once: a GUID the binary does not know, or a binary that
  // cannot instantiate, is the diagram's fault, found when it compiles.
  try {
    block->make_run_resource();
  } catch (const std::runtime_error& e) {
    throw fail(e.what());
  }
  return block;
}

}  // namespace

void register_fmi_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add(
      {"FMU",
       "a Functional Mock-up Unit (FMI 2.0 or 3.0) from another tool: model exchange (its "
       "states integrated by the diagram's solver, its events located) or co-simulation (its "
       "own solver, one doStep per sample_time); ports named after its variables",
       {{"file", K::kText, std::nullopt,
         "the .fmu file, relative to the diagram's directory; unpacked into a private "
         "temporary directory when the diagram compiles, removed at exit"},
        {"interface", K::kText, "",
         "me (model exchange) or cs (co-simulation); default: cs if the FMU offers it, else me"},
        {"sample_time", K::kScalar, "-1",
         "cs: the communication step (s); default: the FMU's DefaultExperiment stepSize"},
        {"inputs", K::kText, "",
         "the input variables to make ports of, comma-separated, in port order; default: "
         "every number input, in the FMU's order"},
        {"outputs", K::kText, "",
         "the output variables to make ports of, as inputs; default: every number output"}},
       {{"(the FMU's inputs)",
         "one port per input variable, named after it; as wide as it "
         "(FMI 3.0 arrays)"}},
       {{"(the FMU's outputs)",
         "one port per output variable, named after it; integers and "
         "Booleans as numbers (1 true, 0 false)"}},
       make_fmu_block,
       "with interface=\"me\": the FMU's event indicators (its time events are stepped to)",
       /*takes_settings=*/true});
}

}  // namespace blockflow::blocks
