#include "parameter_evaluation.h"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace blockflow::detail {

std::string describe(const BlockDefinition& block) {
  return "block '" + block.name + "' (" + block.type + ")";
}

void define_parameters(const DiagramDefinition& diagram,
                       const std::vector<std::pair<std::string, std::string>>& overrides,
                       ExpressionScope& scope) {
  std::vector<std::string> declared;
  for (const ParameterDefinition& p : diagram.parameters) declared.push_back(p.name);
  const SourceLocation command_line{"command line", 0};
  for (const auto& [name, expression] : overrides) {
    if (std::find(declared.begin(), declared.end(), name) == declared.end()) {
      throw DiagramError(command_line, "--set " + name + ": diagram '" + diagram.name +
                                           "' has no parameter '" + name + "'" +
                                           did_you_mean(name, declared));
    }
  }

  std::set<std::string> defined;
  for (const ParameterDefinition& p : diagram.parameters) {
    if (!defined.insert(p.name).second) {
      throw DiagramError(p.where, "parameter '" + p.name + "' is defined twice");
    }
    std::string expression = p.expression;
    SourceLocation where = p.where;
    for (const auto& [name, value] : overrides) {
      if (name == p.name) {
        expression = value;
        where = command_line;
      }
    }
    try {
      scope.define(p.name, scope.scalar(expression));
    } catch (const std::invalid_argument& e) {
      throw DiagramError(where, "parameter '" + p.name + "': " + e.what());
    }
  }
}

ParameterValues evaluate_block_parameters(const BlockDefinition& block, const BlockType& type,
                                          const ExpressionScope& scope) {
  std::vector<std::string> names;
  for (const ParameterSpec& spec : type.parameters) names.push_back(spec.name);
  for (const auto& [name, expression] : block.parameters) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string message =
          describe(block) + " has no parameter '" + name + "'" + did_you_mean(name, names);
      if (names.empty()) message += "; it takes none";
      throw DiagramError(block.where, message);
    }
  }

  ParameterValues values;
  for (const ParameterSpec& spec : type.parameters) {
    const std::string* written = nullptr;
    for (const auto& [name, expression] : block.parameters) {
      if (name == spec.name) written = &expression;
    }
    if (written == nullptr && !spec.default_value) {
      throw DiagramError(block.where, describe(block) + " needs the parameter '" + spec.name +
                                          "' (" + spec.doc + ")");
    }
    const std::string& expression = written ? *written : *spec.default_value;
    ParameterValues::Value value;
    value.kind = spec.kind;
    value.text = expression;
    try {
      switch (spec.kind) {
        case ParameterKind::kScalar:
          value.numbers = Eigen::MatrixXd::Constant(1, 1, scope.scalar(expression));
          break;
        case ParameterKind::kVector:
          value.numbers = scope.vector(expression);
          break;
        case ParameterKind::kMatrix:
          value.numbers = scope.matrix(expression, &value.has_rows);
          break;
        case ParameterKind::kText:
          break;
      }
    } catch (const std::invalid_argument& e) {
      throw DiagramError(block.where,
                         describe(block) + ", parameter '" + spec.name + "': " + e.what());
    }
    values.set(spec.name, std::move(value));
  }
  return values;
}

}  // namespace blockflow::detail
