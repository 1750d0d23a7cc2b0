#include "parameter_evaluation.h"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace blockflow::detail {

std::string describe(const BlockDefinition& block) {
  return "block '" + block.name + "' (" + block.type + ")";
}

ParameterValues evaluate_block_parameters(const BlockDefinition& block, const BlockType& type,
                                          const ExpressionScope& scope) {
  for (const auto& written : block.parameters) {
    const std::string& name = written.first;  // a plain name: a lambda may capture it
    const bool declared = std::any_of(type.parameters.begin(), type.parameters.end(),
                                      [&](const ParameterSpec& spec) { return spec.name == name; });
    if (!declared) {
      std::vector<std::string> names;
      for (const ParameterSpec& spec : type.parameters) names.push_back(spec.name);
      std::string message =
          describe(block) + " has no parameter '" + name + "'" + did_you_mean(name, names);
      message += names.empty() ? "; it takes none" : " (parameters: " + join(names, ", ") + ")";
      throw DiagramError(block.where_of(name), message);
    }
  }

  ParameterValues values;
  values.reserve(type.parameters.size());
  values.set_scope(&scope);
  values.set_where(block.where);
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
      throw DiagramError(block.where_of(spec.name),
                         describe(block) + ", parameter '" + spec.name + "': " + e.what());
    }
    values.set(spec.name, std::move(value));
  }
  for (const ParameterDefinition& set : block.sets) {
    const std::string what = !set.option.empty()
                                 ? set.option + " " + block.name + "." + set.name
                                 : describe(block) + ", <set> of '" + set.name + "'";
    if (!type.takes_settings) {
      throw DiagramError(set.where, what + ": " + describe(block) +
                                        " takes no settings: its parameters are attributes");
    }
    try {
      values.add_setting({set.name, scope.vector(set.expression), set.where});
    } catch (const std::invalid_argument& e) {
      throw DiagramError(set.where, what + ": " + e.what());
    }
  }
  return values;
}

}  // namespace blockflow::detail
