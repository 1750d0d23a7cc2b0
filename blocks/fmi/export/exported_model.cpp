#include "exported_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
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

// "0.25", "2*pi": what the master may set; "sqrt(k / m)" is calculated from others.
bool names_no_parameter(const std::string& expression) {
  try {
    ExpressionScope nothing;
    nothing.value(expression);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

// A compile's faults, one line each, as one line.
std::string one_line(std::string text) {
  while (!text.empty() && text.back() == '\n') text.pop_back();
  std::string out;
  for (char c : text) {
    if (c == '\n') {
      out += "; ";
    } else {
      out += c;
    }
  }
  return out;
}

std::size_t variable_index(const ParameterValues& values) {
  return static_cast<std::size_t>(values.scalar("variable"));
}

// A port block's variable, from its parameter as compiled.
std::size_t variable_index_of(const CompiledBlock& b) {
  for (const auto& [name, expression] : b.parameters) {
    if (name == "variable") return static_cast<std::size_t>(std::stoul(expression));
  }
  throw std::logic_error("a port block without its variable");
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

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error("cannot read " + path);
  return text.str();
}

ExportedModel::ExportedModel(const std::string& diagram_file)
    : file_(diagram_file), definition_(load_diagram_file(diagram_file)) {
  diagram_name_ = definition_.name;
  for (const PluginRequirement& r : definition_.requirements) {
    throw DiagramError(r.where, "an exported FMU cannot load plugin '" + r.plugin +
                                    "': its diagram may use the built-in blocks only");
  }
  if (definition_.inports.empty() && definition_.outports.empty()) {
    throw DiagramError(definition_.where, "diagram '" + definition_.name +
                                              "' has no <inport> or <outport> at its top "
                                              "level: an FMU of it would take and show nothing");
  }
  variables_.push_back({"time", ExportedVariable::Causality::kIndependent, 0, "", {}});
  // An FMU's variables are found by name: each needs its own ("time" is the independent one).
  std::map<std::string, std::string> taken{{"time", "the FMU's independent variable"}};
  auto claim = [&](const std::string& name, const SourceLocation& where, const std::string& what) {
    const auto [it, fresh] = taken.emplace(name, what + " '" + name + "'");
    if (!fresh) {
      throw DiagramError(where, what + " '" + name + "' has the name of " + it->second +
                                    ": an FMU's variables need names of their own");
    }
  };
  // The ports as blocks of the same names, so that the connections naming them still do.
  auto port_block = [&](const PortDefinition& p, const char* type, ExportedVariable::Causality c) {
    BlockDefinition block;
    block.type = type;
    block.name = p.name;
    block.parameters.emplace_back("variable", std::to_string(variables_.size()));
    block.where = p.where;
    claim(p.name, p.where, c == ExportedVariable::Causality::kInput ? "inport" : "outport");
    definition_.blocks.push_back(std::move(block));
    variables_.push_back({p.name, c, 0, "", {}});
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
      claim(p.name, p.where, "parameter");
      // One that names no other parameter ("0.25", "2*pi") is the master's to set.
      const auto causality = names_no_parameter(p.expression)
                                 ? ExportedVariable::Causality::kParameter
                                 : ExportedVariable::Causality::kCalculatedParameter;
      variables_.push_back({p.name, causality, value.numbers(0, 0), p.expression, {}});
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
  find_dependencies(model);
  default_start_ = model.start_time;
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
  // Afresh, not from a preview: an input set since would be an edge at the start time
  // (a triggered subsystem's, an enable's) that a run begun with it never sees.
  begin_run(start, stop);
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
  try {
    model_ = std::make_unique<CompiledModel>(compile(definition, registry_, options));
  } catch (const DiagramError& e) {
    // The diagram compiled as written: the master's values are what changed.
    std::string set;
    for (std::size_t i = 0; i < variables_.size(); ++i) {
      if (variables_[i].causality != ExportedVariable::Causality::kParameter) continue;
      if (values_[i] == variables_[i].start) continue;
      set += (set.empty() ? "" : ", ") + variables_[i].name + " = " + number_text(values_[i]);
    }
    throw std::runtime_error((set.empty() ? std::string() : "with " + set + " (the master's): ") +
                             one_line(e.what()));
  }
  simulation_ = std::make_unique<Simulation>(*model_);
  simulation_->start();
  inputs_changed_ = false;
}

void ExportedModel::find_dependencies(const CompiledModel& model) {
  // Back from each outport through the outputs that depend on inputs at the same instant
  // (DependsOn, Feedthrough), to the inports reached; a state, a delay or a held discrete
  // output ends a path. An algebraic output counts as depending on every input.
  std::map<const Block*, std::size_t> inport_variable;
  std::vector<std::size_t> outport_block(variables_.size(), model.blocks.size());
  for (std::size_t b = 0; b < model.blocks.size(); ++b) {
    const CompiledBlock& cb = model.blocks[b];
    if (cb.type != kInportType && cb.type != kOutportType) continue;
    const std::size_t v = variable_index_of(cb);
    if (cb.type == kInportType) inport_variable[cb.block.get()] = v;
    if (cb.type == kOutportType) outport_block[v] = b;
  }
  for (std::size_t v = 0; v < variables_.size(); ++v) {
    if (outport_block[v] == model.blocks.size()) continue;
    std::set<std::size_t> inputs;
    std::set<std::pair<int, int>> seen;  // (block, output port)
    std::vector<PortRef> pending{model.blocks[outport_block[v]].drivers[0]};
    while (!pending.empty()) {
      const PortRef at = pending.back();
      pending.pop_back();
      if (at.block < 0 || !seen.insert({at.block, at.port}).second) continue;
      const CompiledBlock& cb = model.blocks[static_cast<std::size_t>(at.block)];
      const auto inport = inport_variable.find(cb.block.get());
      if (inport != inport_variable.end()) {
        inputs.insert(inport->second);
        continue;
      }
      const PortDeclaration& out = cb.block->outputs()[static_cast<std::size_t>(at.port)];
      const std::vector<PortDeclaration>& ins = cb.block->inputs();
      for (std::size_t i = 0; i < ins.size(); ++i) {
        const std::vector<int>& listed = out.depends_on.indices();
        const bool depends =
            out.algebraic_residual != kNotAlgebraic ||
            (out.depends_on.on_direct_inputs() && ins[i].feedthrough == Feedthrough::kDirect) ||
            std::find(listed.begin(), listed.end(), static_cast<int>(i)) != listed.end();
        if (depends && out.state == kNotState) pending.push_back(cb.drivers[i]);
      }
    }
    variables_[v].depends_on.assign(inputs.begin(), inputs.end());
  }
}

void ExportedModel::calculate_parameters() {
  // In the diagram's order, as its compile evaluates them, the master's values in place.
  std::map<std::string, std::size_t> parameters;  // the FMU's, by name
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    const ExportedVariable::Causality c = variables_[i].causality;
    if (c == ExportedVariable::Causality::kParameter ||
        c == ExportedVariable::Causality::kCalculatedParameter) {
      parameters[variables_[i].name] = i;
    }
  }
  ExpressionScope scope;
  for (const ParameterDefinition& p : definition_.parameters) {
    const auto v = parameters.find(p.name);
    if (v != parameters.end() &&
        variables_[v->second].causality == ExportedVariable::Causality::kParameter) {
      scope.define(p.name, values_[v->second]);
      continue;
    }
    const ExpressionScope::Value value = scope.value(p.expression);
    scope.define(p.name, value);
    if (v != parameters.end()) values_[v->second] = value.numbers(0, 0);  // a calculated one
  }
}

bool ExportedModel::do_step(double t, double h) {
  if (!started_ || simulation_ == nullptr) throw std::logic_error("no run to step");
  if (!(h >= 0) || !std::isfinite(h)) {
    throw std::invalid_argument("the step size must be finite and not negative: " + number_text(h));
  }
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
  return simulation_ != nullptr ? simulation_->time() : end_time_;
}

void ExportedModel::finish() {
  if (simulation_ == nullptr) return;
  end_time_ = simulation_->time();
  simulation_->finish();
  simulation_.reset();
}

void ExportedModel::reset() {
  started_ = false;
  end_time_ = 0;
  simulation_.reset();
  model_.reset();
  for (std::size_t i = 0; i < variables_.size(); ++i) values_[i] = variables_[i].start;
  inputs_changed_ = false;
}

}  // namespace blockflow::fmi
