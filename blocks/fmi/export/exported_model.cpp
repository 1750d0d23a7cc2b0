#include "exported_model.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "blockflow/compiler.h"
#include "blockflow/error.h"
#include "blockflow/expression.h"
#include "blockflow/text.h"
#include "exported_ports.h"
#include "library.h"

namespace blockflow::fmi {
namespace {

// The port blocks' type names: what a message about one says ("block 'y' (Outport)").
constexpr const char* kInportType = "Inport";
constexpr const char* kOutportType = "Outport";

// "0.25", " 1e-3 ": what the master may set; "sqrt(k / m)" is calculated.
bool is_number(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  std::strtod(begin, &end);
  if (end == begin) return false;
  while (*end == ' ' || *end == '\t') ++end;
  return *end == '\0';
}

std::size_t variable_index(const ParameterValues& values) {
  return static_cast<std::size_t>(values.scalar("variable"));
}

}  // namespace

std::string instantiation_token(const std::string& diagram_text) {
  // FNV-1a, twice with different seeds: 128 bits as a GUID's five groups.
  auto fnv = [&](std::uint64_t hash) {
    for (unsigned char c : diagram_text) hash = (hash ^ c) * 1099511628211ULL;
    return hash;
  };
  const std::uint64_t a = fnv(14695981039346656037ULL), b = fnv(0x6c62272e07bb0142ULL);
  char text[40];
  std::snprintf(text, sizeof text, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(a >> 32),
                static_cast<unsigned>((a >> 16) & 0xffff), static_cast<unsigned>(a & 0xffff),
                static_cast<unsigned>(b >> 48),
                static_cast<unsigned long long>(b & 0xffffffffffffULL));
  return text;
}

ExportedModel::ExportedModel(const std::string& diagram_file)
    : file_(diagram_file), definition_(load_diagram_file(diagram_file)) {
  diagram_name_ = definition_.name;
  for (const PluginRequirement& r : definition_.requirements) {
    throw DiagramError(r.where, "an exported FMU cannot load plugin '" + r.plugin +
                                    "': its diagram may use the built-in blocks only");
  }
  variables_.push_back({"time", ExportedVariable::Causality::kIndependent, 0, ""});
  // The ports as blocks of the same names, so that the connections naming them still do.
  auto port_block = [&](const PortDefinition& p, const char* type, ExportedVariable::Causality c) {
    BlockDefinition block;
    block.type = type;
    block.name = p.name;
    block.parameters.emplace_back("variable", std::to_string(variables_.size()));
    block.where = p.where;
    definition_.blocks.push_back(std::move(block));
    variables_.push_back({p.name, c, 0, ""});
  };
  for (const PortDefinition& p : definition_.inports) {
    port_block(p, kInportType, ExportedVariable::Causality::kInput);
  }
  for (const PortDefinition& p : definition_.outports) {
    port_block(p, kOutportType, ExportedVariable::Causality::kOutput);
  }
  definition_.inports.clear();
  definition_.outports.clear();
  // Scalar parameters are the FMU's; a vector or matrix stays the diagram's own.
  ExpressionScope scope;
  for (const ParameterDefinition& p : definition_.parameters) {
    ExpressionScope::Value value;
    try {
      value = scope.value(p.expression);
    } catch (const std::invalid_argument& e) {
      throw DiagramError(p.where, "parameter '" + p.name + "': " + e.what());
    }
    scope.define(p.name, value);
    if (value.numbers.size() == 1) {
      const auto causality = is_number(p.expression)
                                 ? ExportedVariable::Causality::kParameter
                                 : ExportedVariable::Causality::kCalculatedParameter;
      variables_.push_back({p.name, causality, value.numbers(0, 0), p.expression});
    }
  }
  values_.resize(variables_.size());
  for (std::size_t i = 0; i < variables_.size(); ++i) values_[i] = variables_[i].start;

  registry_ = builtin_registry();
  const std::vector<ParameterSpec> variable{
      {"variable", ParameterKind::kScalar, std::nullopt, "its value reference"}};
  registry_.add({kInportType,
                 "an exported FMU's input",
                 variable,
                 {},
                 {{"y", "the input"}},
                 [this](const ParameterValues& v) {
                   return std::make_unique<ExportedInput>(&values_[variable_index(v)]);
                 }});
  registry_.add({kOutportType,
                 "an exported FMU's output",
                 variable,
                 {{"u", "the output"}},
                 {},
                 [this](const ParameterValues& v) {
                   return std::make_unique<ExportedOutput>(&values_[variable_index(v)]);
                 }});
  // Checked now; and the step it derives from its own span kept, which a master's stop
  // time must not change (a fixed-step solver's default step is a thousandth of the run).
  const CompiledModel model = compile(definition_, registry_);
  default_stop_ = model.stop_time;
  step_ = model.step;
  if (!definition_.simulation.step) definition_.simulation.step = number_text(model.step);
}

ExportedModel::~ExportedModel() = default;

void ExportedModel::set(std::size_t variable, double value) {
  const ExportedVariable& v = variables_.at(variable);
  if (v.causality == ExportedVariable::Causality::kParameter && started()) {
    throw std::invalid_argument("parameter '" + v.name + "' is fixed once the run has started");
  }
  if (v.causality == ExportedVariable::Causality::kCalculatedParameter) {
    throw std::invalid_argument("parameter '" + v.name + "' is calculated (" + v.expression +
                                "), not set");
  }
  if (v.causality != ExportedVariable::Causality::kParameter &&
      v.causality != ExportedVariable::Causality::kInput) {
    throw std::invalid_argument("'" + v.name + "' is not an input or a parameter");
  }
  if (v.causality == ExportedVariable::Causality::kInput && values_[variable] != value) {
    inputs_changed_ = true;
  }
  if (v.causality == ExportedVariable::Causality::kParameter && simulation_ != nullptr) {
    simulation_.reset();  // a preview's, made with the parameter's value before
    model_.reset();
  }
  values_[variable] = value;
}

double ExportedModel::get(std::size_t variable) {
  const ExportedVariable& v = variables_.at(variable);
  if (v.causality == ExportedVariable::Causality::kIndependent) return time();
  if (v.causality == ExportedVariable::Causality::kOutput && simulation_ != nullptr &&
      inputs_changed_) {
    simulation_->refresh_outputs();
    inputs_changed_ = false;
  }
  return values_[variable];
}

void ExportedModel::start(double start, std::optional<double> stop) {
  // A preview's run is the run, if nothing changed since but the inputs.
  if (simulation_ == nullptr || model_->start_time != start ||
      model_->stop_time != stop.value_or(std::numeric_limits<double>::max())) {
    begin_run(start, stop);
  }
  started_ = true;
}

void ExportedModel::preview(double start, std::optional<double> stop) {
  if (started_) return;
  if (simulation_ == nullptr) begin_run(start, stop);
}

void ExportedModel::begin_run(double start, std::optional<double> stop) {
  CompileOptions options;
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].causality != ExportedVariable::Causality::kParameter) continue;
    // The shortest text that reads back as the same double: the value, exactly.
    options.parameter_overrides.push_back({variables_[i].name, number_text(values_[i]), "fmi"});
  }
  calculate_parameters();
  // No stop time: as far as the master asks (it is the one that counts the steps).
  options.stop = number_text(stop.value_or(std::numeric_limits<double>::max()));
  options.force = true;
  DiagramDefinition definition = definition_;
  definition.simulation.start = number_text(start);
  simulation_.reset();
  model_ = std::make_unique<CompiledModel>(compile(definition, registry_, options));
  simulation_ = std::make_unique<Simulation>(*model_);
  simulation_->start();
  inputs_changed_ = false;
}

void ExportedModel::calculate_parameters() {
  // In the diagram's order, as its compile evaluates them, the master's values in place.
  ExpressionScope scope;
  std::size_t v = 0;
  for (const ParameterDefinition& p : definition_.parameters) {
    while (v < variables_.size() && variables_[v].name != p.name) ++v;
    if (v < variables_.size() &&
        variables_[v].causality == ExportedVariable::Causality::kParameter) {
      scope.define(p.name, values_[v]);
      continue;
    }
    const ExpressionScope::Value value = scope.value(p.expression);
    scope.define(p.name, value);
    if (v < variables_.size()) values_[v] = value.numbers(0, 0);  // a calculated one
  }
}

bool ExportedModel::do_step(double t, double h) {
  if (!started_) throw std::logic_error("doStep before initialization");
  const double now = simulation_->time();
  if (!same_time(t, now)) {
    throw std::invalid_argument("the step starts at t = " + number_text(t) +
                                ", but the model is at t = " + number_text(now));
  }
  if (inputs_changed_) {
    simulation_->refresh_outputs();
    inputs_changed_ = false;
  }
  return simulation_->advance_to(t + h);
}

double ExportedModel::time() const {
  return simulation_ != nullptr ? simulation_->time() : 0;
}

void ExportedModel::reset() {
  started_ = false;
  simulation_.reset();
  model_.reset();
  for (std::size_t i = 0; i < variables_.size(); ++i) values_[i] = variables_[i].start;
  inputs_changed_ = false;
}

}  // namespace blockflow::fmi
