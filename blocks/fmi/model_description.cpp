#include "fmi/model_description.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <tinyxml2.h>

namespace blockflow::fmi {

namespace {

using tinyxml2::XMLElement;

[[noreturn]] void fail(int line, const std::string& message) {
  throw std::runtime_error("modelDescription.xml:" + std::to_string(line) + ": " + message);
}
[[noreturn]] void fail(const XMLElement* e, const std::string& message) {
  fail(e->GetLineNum(), message);
}

const char* attribute(const XMLElement* e, const char* name) {
  return e->Attribute(name);
}
std::string required(const XMLElement* e, const char* name) {
  const char* value = e->Attribute(name);
  if (value == nullptr) fail(e, std::string("<") + e->Name() + "> has no " + name);
  return value;
}
bool flag(const XMLElement* e, const char* name) {
  const char* value = e->Attribute(name);
  return value != nullptr && (std::strcmp(value, "true") == 0 || std::strcmp(value, "1") == 0);
}
std::uint64_t whole_number(const XMLElement* e, const char* name, const std::string& text) {
  std::uint64_t n = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, n);
  if (ec != std::errc() || ptr != end) {
    fail(e, std::string(name) + "=\"" + text + "\" is not a whole number");
  }
  return n;
}
std::optional<double> number(const XMLElement* e, const char* name) {
  const char* value = e->Attribute(name);
  if (value == nullptr) return std::nullopt;
  char* end = nullptr;
  const double d = std::strtod(value, &end);
  if (end == value || *end != '\0')
    fail(e, std::string(name) + "=\"" + value + "\" is not a number");
  return d;
}

// Space-separated values of one start attribute (an FMI 3.0 array's elements).
std::vector<double> start_values(const XMLElement* e, const char* text, ValueType type) {
  std::vector<double> values;
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    if (type == ValueType::kBoolean) {
      if (word == "true" || word == "1") {
        values.push_back(1);
      } else if (word == "false" || word == "0") {
        values.push_back(0);
      } else {
        fail(e, "start=\"" + std::string(text) + "\" is not a Boolean");
      }
      continue;
    }
    char* end = nullptr;
    const double d = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0') {
      fail(e, "start=\"" + std::string(text) + "\" is not a number");
    }
    values.push_back(d);
  }
  return values;
}

std::optional<ValueType> type_of_element(const char* name, FmiVersion version) {
  static const std::pair<const char*, ValueType> fmi2[] = {{"Real", ValueType::kFloat64},
                                                           {"Integer", ValueType::kInt32},
                                                           {"Enumeration", ValueType::kInt32},
                                                           {"Boolean", ValueType::kBoolean},
                                                           {"String", ValueType::kString}};
  static const std::pair<const char*, ValueType> fmi3[] = {
      {"Float64", ValueType::kFloat64},   {"Float32", ValueType::kFloat32},
      {"Int8", ValueType::kInt8},         {"UInt8", ValueType::kUInt8},
      {"Int16", ValueType::kInt16},       {"UInt16", ValueType::kUInt16},
      {"Int32", ValueType::kInt32},       {"UInt32", ValueType::kUInt32},
      {"Int64", ValueType::kInt64},       {"UInt64", ValueType::kUInt64},
      {"Enumeration", ValueType::kInt64}, {"Boolean", ValueType::kBoolean},
      {"String", ValueType::kString},     {"Binary", ValueType::kBinary},
      {"Clock", ValueType::kClock}};
  if (version == FmiVersion::k2) {
    for (const auto& [n, t] : fmi2) {
      if (std::strcmp(n, name) == 0) return t;
    }
  } else {
    for (const auto& [n, t] : fmi3) {
      if (std::strcmp(n, name) == 0) return t;
    }
  }
  return std::nullopt;
}

// What FMI 2.0 numbers value references within: Real, Integer (and Enumeration), Boolean,
// String each have their own.
int reference_family(ValueType t, FmiVersion version) {
  return version == FmiVersion::k3 ? 0 : static_cast<int>(t);
}

Interface read_interface(const XMLElement* e) {
  Interface i;
  i.model_identifier = required(e, "modelIdentifier");
  i.can_handle_variable_step = flag(e, "canHandleVariableCommunicationStepSize");
  i.once_per_process = flag(e, "canBeInstantiatedOnlyOncePerProcess");
  i.needs_execution_tool = flag(e, "needsExecutionTool");
  if (i.model_identifier.empty() || i.model_identifier.find_first_of("/\\") != std::string::npos ||
      i.model_identifier.find("..") != std::string::npos) {
    fail(e, "modelIdentifier=\"" + i.model_identifier + "\" is not a file name");
  }
  return i;
}

Variable read_fmi2_variable(const XMLElement* e) {
  Variable v;
  v.line = e->GetLineNum();
  v.name = required(e, "name");
  if (const char* d = attribute(e, "description")) v.description = d;
  v.value_reference =
      static_cast<std::uint32_t>(whole_number(e, "valueReference", required(e, "valueReference")));
  if (const char* c = attribute(e, "causality")) v.causality = c;
  v.variability = "continuous";
  const XMLElement* typed = e->FirstChildElement();
  while (typed != nullptr && !type_of_element(typed->Name(), FmiVersion::k2)) {
    typed = typed->NextSiblingElement();
  }
  if (typed == nullptr) fail(e, "variable '" + v.name + "' has no type element");
  v.type = *type_of_element(typed->Name(), FmiVersion::k2);
  if (v.type != ValueType::kFloat64) v.variability = "discrete";
  if (const char* c = attribute(e, "variability")) v.variability = c;
  if (const char* d = typed->Attribute("derivative")) {
    v.derivative_of = static_cast<std::uint32_t>(whole_number(typed, "derivative", d));
  }
  if (const char* start = typed->Attribute("start")) {
    if (v.type == ValueType::kString) {
      v.start_text = start;
    } else {
      v.start = start_values(typed, start, v.type);
    }
  }
  return v;
}

Variable read_fmi3_variable(const XMLElement* e, ValueType type) {
  Variable v;
  v.line = e->GetLineNum();
  v.type = type;
  v.name = required(e, "name");
  if (const char* d = attribute(e, "description")) v.description = d;
  v.value_reference =
      static_cast<std::uint32_t>(whole_number(e, "valueReference", required(e, "valueReference")));
  if (const char* c = attribute(e, "causality")) v.causality = c;
  v.variability =
      type == ValueType::kFloat64 || type == ValueType::kFloat32 ? "continuous" : "discrete";
  if (const char* c = attribute(e, "variability")) v.variability = c;
  if (type == ValueType::kString || type == ValueType::kBinary) {
    if (const XMLElement* s = e->FirstChildElement("Start")) {
      if (const char* value = s->Attribute("value")) v.start_text = value;
    }
  } else if (const char* start = e->Attribute("start")) {
    if (type != ValueType::kClock) v.start = start_values(e, start, type);
  }
  if (const char* d = e->Attribute("derivative")) {
    v.derivative_of = static_cast<std::uint32_t>(whole_number(e, "derivative", d));
  }
  for (const XMLElement* d = e->FirstChildElement("Dimension"); d != nullptr;
       d = d->NextSiblingElement("Dimension")) {
    Variable::Dimension dimension;
    if (const char* s = d->Attribute("start")) dimension.size = whole_number(d, "start", s);
    if (const char* r = d->Attribute("valueReference")) {
      dimension.parameter = static_cast<std::uint32_t>(whole_number(d, "valueReference", r));
    }
    if (!dimension.size && !dimension.parameter) fail(d, "a <Dimension> without a size");
    v.dimensions.push_back(dimension);
  }
  return v;
}

// FMI 2.0 names variables in ModelStructure by their 1-based index in ModelVariables.
int fmi2_index(const XMLElement* e, const ModelDescription& m, const char* name,
               const std::string& text) {
  const std::uint64_t index = whole_number(e, name, text);
  if (index < 1 || index > m.variables.size()) {
    fail(e, std::string(name) + "=\"" + text + "\" names no variable");
  }
  return static_cast<int>(index - 1);
}

std::vector<std::string> words_of(const char* text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

void read_structure(const XMLElement* structure, ModelDescription& m) {
  if (structure == nullptr) return;
  const bool fmi2 = m.version == FmiVersion::k2;
  // The variable an element of ModelStructure names.
  auto named = [&](const XMLElement* e, const char* attr, const std::string& text) {
    if (fmi2) return fmi2_index(e, m, attr, text);
    const auto vr = static_cast<std::uint32_t>(whole_number(e, attr, text));
    const int v = m.find_reference(vr, ValueType::kFloat64);
    if (v < 0) fail(e, std::string(attr) + "=\"" + text + "\" names no variable");
    return v;
  };
  auto read_output = [&](const XMLElement* e, const char* attr) {
    const int v = named(e, attr, required(e, attr));
    if (const char* deps = e->Attribute("dependencies")) {
      std::vector<int> on;
      for (const std::string& w : words_of(deps)) on.push_back(named(e, "dependencies", w));
      m.output_dependencies.emplace_back(v, std::move(on));
    }
  };
  // The state a derivative is of: FMI 2.0's `derivative` is an index, FMI 3.0's a reference.
  auto add_state = [&](const XMLElement* e, int derivative) {
    const Variable& d = m.variables[derivative];
    if (!d.derivative_of) fail(e, "'" + d.name + "' is listed as a derivative but has none");
    const std::string of = std::to_string(*d.derivative_of);
    const int state = fmi2 ? fmi2_index(e, m, "derivative", of) : named(e, "derivative", of);
    m.states.push_back({state, derivative});
  };
  if (fmi2) {
    if (const XMLElement* outputs = structure->FirstChildElement("Outputs")) {
      for (const XMLElement* u = outputs->FirstChildElement("Unknown"); u != nullptr;
           u = u->NextSiblingElement("Unknown")) {
        read_output(u, "index");
      }
    }
    if (const XMLElement* derivatives = structure->FirstChildElement("Derivatives")) {
      for (const XMLElement* u = derivatives->FirstChildElement("Unknown"); u != nullptr;
           u = u->NextSiblingElement("Unknown")) {
        add_state(u, named(u, "index", required(u, "index")));
      }
    }
  } else {
    for (const XMLElement* e = structure->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string kind = e->Name();
      if (kind == "Output") {
        read_output(e, "valueReference");
      } else if (kind == "ContinuousStateDerivative") {
        add_state(e, named(e, "valueReference", required(e, "valueReference")));
      } else if (kind == "EventIndicator") {
        const int v = named(e, "valueReference", required(e, "valueReference"));
        m.event_indicators += static_cast<int>(m.elements(m.variables[v]));
      }
    }
  }
}

}  // namespace

const char* type_name(ValueType type, FmiVersion version) {
  const bool fmi2 = version == FmiVersion::k2;
  switch (type) {
    case ValueType::kFloat64:
      return fmi2 ? "Real" : "Float64";
    case ValueType::kFloat32:
      return "Float32";
    case ValueType::kInt8:
      return "Int8";
    case ValueType::kUInt8:
      return "UInt8";
    case ValueType::kInt16:
      return "Int16";
    case ValueType::kUInt16:
      return "UInt16";
    case ValueType::kInt32:
      return fmi2 ? "Integer" : "Int32";
    case ValueType::kUInt32:
      return "UInt32";
    case ValueType::kInt64:
      return "Int64";
    case ValueType::kUInt64:
      return "UInt64";
    case ValueType::kBoolean:
      return "Boolean";
    case ValueType::kString:
      return "String";
    case ValueType::kBinary:
      return "Binary";
    case ValueType::kClock:
      return "Clock";
  }
  return "?";
}

int ModelDescription::find(const std::string& name) const {
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (variables[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int ModelDescription::find_reference(std::uint32_t value_reference, ValueType type) const {
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (variables[i].value_reference == value_reference &&
        reference_family(variables[i].type, version) == reference_family(type, version)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

std::uint64_t ModelDescription::elements(const Variable& v) const {
  std::uint64_t n = 1;
  for (const Variable::Dimension& d : v.dimensions) {
    std::uint64_t size = 0;
    if (d.size) {
      size = *d.size;
    } else {
      const int p = find_reference(*d.parameter, ValueType::kUInt64);
      if (p < 0 || variables[p].start.size() != 1 || variables[p].start[0] < 0) {
        fail(v.line, "the size of '" + v.name + "' is the value reference " +
                         std::to_string(*d.parameter) + ", which is no structural parameter");
      }
      size = static_cast<std::uint64_t>(variables[p].start[0]);
    }
    if (size > (std::uint64_t{1} << 26) || n * size > (std::uint64_t{1} << 26)) {
      fail(v.line, "'" + v.name + "' has more than 2^26 elements");
    }
    n *= size;
  }
  return n;
}

ModelDescription read_model_description(const std::string& xml) {
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    fail(document.ErrorLineNum(), std::string("not XML: ") + document.ErrorStr());
  }
  const XMLElement* root = document.RootElement();
  if (root == nullptr || std::strcmp(root->Name(), "fmiModelDescription") != 0) {
    fail(root == nullptr ? 1 : root->GetLineNum(), "the root element is not <fmiModelDescription>");
  }
  ModelDescription m;
  m.fmi_version = required(root, "fmiVersion");
  if (m.fmi_version.rfind("2.", 0) == 0) {
    m.version = FmiVersion::k2;
  } else if (m.fmi_version.rfind("3.", 0) == 0) {
    m.version = FmiVersion::k3;
  } else {
    fail(root, "fmiVersion=\"" + m.fmi_version + "\": blockflow imports FMI 2.0 and 3.0");
  }
  const bool fmi2 = m.version == FmiVersion::k2;
  m.model_name = required(root, "modelName");
  m.token = required(root, fmi2 ? "guid" : "instantiationToken");
  if (const XMLElement* e = root->FirstChildElement("ModelExchange")) {
    m.model_exchange = read_interface(e);
  }
  if (const XMLElement* e = root->FirstChildElement("CoSimulation")) {
    m.co_simulation = read_interface(e);
  }
  if (const XMLElement* e = root->FirstChildElement("DefaultExperiment")) {
    m.default_experiment = {number(e, "startTime"), number(e, "stopTime"), number(e, "tolerance"),
                            number(e, "stepSize")};
  }
  if (const XMLElement* variables = root->FirstChildElement("ModelVariables")) {
    for (const XMLElement* e = variables->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      if (fmi2) {
        if (std::strcmp(e->Name(), "ScalarVariable") == 0) {
          m.variables.push_back(read_fmi2_variable(e));
        }
      } else if (const auto type = type_of_element(e->Name(), FmiVersion::k3)) {
        m.variables.push_back(read_fmi3_variable(e, *type));
      }
    }
  }
  if (fmi2) {
    if (const char* n = root->Attribute("numberOfEventIndicators")) {
      const std::uint64_t count = whole_number(root, "numberOfEventIndicators", n);
      if (count > (1u << 26)) fail(root, "numberOfEventIndicators is larger than 2^26");
      m.event_indicators = static_cast<int>(count);
    }
  }
  read_structure(root->FirstChildElement("ModelStructure"), m);
  return m;
}

}  // namespace blockflow::fmi
