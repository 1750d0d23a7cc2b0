// An FMU's modelDescription.xml (FMI 2.0 section 2.2, FMI 3.0 section 2.4), read into what
// the FMU block needs: its interfaces, its variables, its states and event indicators.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace blockflow::fmi {

enum class FmiVersion { k2, k3 };

// A variable's type, as the getter and setter that reach it (FMI 2.0's Real, Integer,
// Boolean, String and Enumeration; FMI 3.0's own).
enum class ValueType {
  kFloat64,  // FMI 2.0 Real
  kFloat32,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,  // FMI 2.0 Integer and Enumeration
  kUInt32,
  kInt64,  // FMI 3.0 Enumeration
  kUInt64,
  kBoolean,
  kString,
  kBinary,
  kClock,
};
const char* type_name(ValueType type, FmiVersion version);
inline bool is_number(ValueType t) {
  return t != ValueType::kString && t != ValueType::kBinary && t != ValueType::kClock;
}

struct Variable {
  std::string name;
  std::string description;
  std::uint32_t value_reference = 0;
  std::string causality = "local";  // parameter, calculatedParameter, input, output, local, …
  std::string variability = "continuous";
  ValueType type = ValueType::kFloat64;
  std::vector<double> start;  // numbers, one per element; empty: none given
  std::string start_text;     // a String's
  // FMI 3.0 arrays: each dimension's size, or the value reference of the structural
  // parameter that holds it (resolved by ModelDescription::elements).
  struct Dimension {
    std::optional<std::uint64_t> size;
    std::optional<std::uint32_t> parameter;
  };
  std::vector<Dimension> dimensions;
  // A derivative's `derivative` attribute: the state's 1-based index in FMI 2.0, its value
  // reference in FMI 3.0.
  std::optional<std::uint32_t> derivative_of;
  int line = 0;  // in modelDescription.xml
};

struct Interface {
  std::string model_identifier;  // the shared library's name, without extension
  bool can_handle_variable_step = false;
  bool once_per_process = false;  // canBeInstantiatedOnlyOncePerProcess
  bool needs_execution_tool = false;
};

struct ModelDescription {
  FmiVersion version = FmiVersion::k2;
  std::string fmi_version;  // as written: "2.0", "3.0"
  std::string model_name;
  std::string token;  // FMI 2.0 guid, FMI 3.0 instantiationToken
  std::optional<Interface> model_exchange, co_simulation;
  std::vector<Variable> variables;
  // The continuous states, in the FMU's order: each state's and its derivative's variable
  // (indices into `variables`).
  struct State {
    int variable = -1;
    int derivative = -1;
  };
  std::vector<State> states;
  int event_indicators = 0;  // elements
  // Per output variable (index into `variables`) that ModelStructure lists with its
  // dependencies: the variables it depends on directly. An output not listed, or listed
  // without dependencies, depends on every input.
  std::vector<std::pair<int, std::vector<int>>> output_dependencies;
  struct Experiment {
    std::optional<double> start, stop, tolerance, step;
  } default_experiment;

  // The index of the variable of that name or value reference (of `type`'s family: FMI 2.0
  // numbers value references per type), or -1.
  int find(const std::string& name) const;
  int find_reference(std::uint32_t value_reference, ValueType type) const;
  // Elements of a variable: 1 for a scalar, the product of its dimensions for an array.
  std::uint64_t elements(const Variable& v) const;
};

// Reads `xml` (the text of modelDescription.xml); throws std::runtime_error whose message
// starts "modelDescription.xml:LINE: " on a fault.
ModelDescription read_model_description(const std::string& xml);

}  // namespace blockflow::fmi
