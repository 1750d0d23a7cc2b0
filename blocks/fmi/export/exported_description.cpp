#include "exported_description.h"

#include <sstream>
#include <vector>

#include "blockflow/text.h"

namespace blockflow::fmi {
namespace {

// XML attribute text.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

using Causality = ExportedVariable::Causality;

// What both versions write the same way.
const char* causality_text(Causality c) {
  switch (c) {
    case Causality::kIndependent:
      return "independent";
    case Causality::kParameter:
      return "parameter";
    case Causality::kCalculatedParameter:
      return "calculatedParameter";
    case Causality::kInput:
      return "input";
    case Causality::kOutput:
      return "output";
  }
  return "";
}

// causality, variability and initial.
std::string attributes_of(const ExportedVariable& v) {
  std::string a = std::string(" causality=\"") + causality_text(v.causality) + "\"";
  switch (v.causality) {
    case Causality::kIndependent:
    case Causality::kInput:
      a += " variability=\"continuous\"";
      break;
    case Causality::kOutput:
      a += " variability=\"continuous\" initial=\"calculated\"";
      break;
    case Causality::kParameter:
      a += " variability=\"fixed\" initial=\"exact\"";
      break;
    case Causality::kCalculatedParameter:
      a += " variability=\"fixed\" initial=\"calculated\"";
      break;
  }
  return a;
}

// An output's direct feedthrough (FMI 2.0 section 2.2.8, FMI 3.0 section 2.4.8): the
// inputs it depends on, by index from 1 (2.0) or value reference (3.0); none listed, none.
std::string dependencies(const ExportedVariable& v, bool v3) {
  std::string list, kinds;
  for (std::size_t input : v.depends_on) {
    if (!list.empty()) {
      list += ' ';
      kinds += ' ';
    }
    list += std::to_string(v3 ? input : input + 1);
    kinds += "dependent";
  }
  std::string a = " dependencies=\"" + list + "\"";
  if (!list.empty()) a += " dependenciesKind=\"" + kinds + "\"";
  return a;
}

bool has_start(const ExportedVariable& v) {
  return v.causality == Causality::kInput || v.causality == Causality::kParameter;
}

}  // namespace

std::string exported_model_description(const ExportedModel& model, int fmi_version,
                                       const std::string& id, const std::string& token) {
  const bool v3 = fmi_version == 3;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<fmiModelDescription fmiVersion=\"" << (v3 ? "3.0" : "2.0") << "\" modelName=\""
    << escaped(model.name()) << "\" " << (v3 ? "instantiationToken" : "guid") << "=\"" << token
    << "\" generationTool=\"blockflow\" variableNamingConvention=\"flat\"";
  if (!v3) x << " numberOfEventIndicators=\"0\"";
  x << ">\n  <CoSimulation modelIdentifier=\"" << id
    << "\" canHandleVariableCommunicationStepSize=\"true\"";
  if (!v3) {
    // FMI 2.0 spells out what 3.0 leaves to its defaults (all false).
    x << " canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\""
      << " canBeInstantiatedOnlyOncePerProcess=\"false\""
      << " canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\""
      << " canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"";
  }
  x << "/>\n  <DefaultExperiment startTime=\"" << number_text(model.default_start())
    << "\" stopTime=\"" << number_text(model.default_stop()) << "\" stepSize=\""
    << number_text(model.step()) << "\"/>\n  <ModelVariables>\n";
  const std::vector<ExportedVariable>& variables = model.variables();
  // FMI 2.0: their indices from 1; 3.0: value references. Initial unknowns: the outputs
  // and the calculated parameters.
  std::vector<std::size_t> outputs, initial_unknowns;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const ExportedVariable& v = variables[i];
    if (v.causality == Causality::kOutput) outputs.push_back(v3 ? i : i + 1);
    if (v.causality == Causality::kOutput || v.causality == Causality::kCalculatedParameter) {
      initial_unknowns.push_back(v3 ? i : i + 1);
    }
    const std::string common = "name=\"" + escaped(v.name) + "\" valueReference=\"" +
                               std::to_string(i) + "\"" + attributes_of(v);
    const std::string start = has_start(v) ? " start=\"" + number_text(v.start) + "\"" : "";
    if (v3) {
      x << "    <Float64 " << common << start << "/>\n";
    } else {
      x << "    <ScalarVariable " << common << "><Real" << start << "/></ScalarVariable>\n";
    }
  }
  x << "  </ModelVariables>\n  <ModelStructure>\n";
  if (v3) {
    for (std::size_t vr : outputs) {
      x << "    <Output valueReference=\"" << vr << "\"" << dependencies(variables[vr], v3)
        << "/>\n";
    }
    for (std::size_t vr : initial_unknowns) {
      x << "    <InitialUnknown valueReference=\"" << vr << "\"/>\n";
    }
  } else {
    if (!outputs.empty()) {
      x << "    <Outputs>\n";
      for (std::size_t index : outputs) {
        x << "      <Unknown index=\"" << index << "\"" << dependencies(variables[index - 1], v3)
          << "/>\n";
      }
      x << "    </Outputs>\n";
    }
    if (!initial_unknowns.empty()) {
      x << "    <InitialUnknowns>\n";
      for (std::size_t index : initial_unknowns) {
        x << "      <Unknown index=\"" << index << "\"/>\n";
      }
      x << "    </InitialUnknowns>\n";
    }
  }
  x << "  </ModelStructure>\n</fmiModelDescription>\n";
  return x.str();
}

}  // namespace blockflow::fmi
