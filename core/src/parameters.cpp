#include "blockflow/parameters.h"

#include <stdexcept>

#include "blockflow/expression.h"

namespace blockflow {

void ParameterValues::set(const std::string& name, Value value) {
  for (auto& [n, v] : values_) {
    if (n == name) {
      v = std::move(value);
      return;
    }
  }
  values_.emplace_back(name, std::move(value));
}

const ParameterValues::Value& ParameterValues::find(std::string_view name) const {
  for (const auto& [n, v] : values_) {
    if (n == name) return v;
  }
  throw std::logic_error("block asked for undeclared parameter '" + std::string(name) + "'");
}

double ParameterValues::scalar(std::string_view name) const {
  const Value& v = find(name);
  if (v.kind != ParameterKind::kScalar) {
    throw std::logic_error("parameter '" + std::string(name) + "' is not a scalar");
  }
  return v.numbers(0, 0);
}

Eigen::VectorXd ParameterValues::vector(std::string_view name) const {
  const Value& v = find(name);
  if (v.kind == ParameterKind::kText) {
    throw std::logic_error("parameter '" + std::string(name) + "' is text");
  }
  return Eigen::Map<const Eigen::VectorXd>(v.numbers.data(), v.numbers.size());
}

const Eigen::MatrixXd& ParameterValues::matrix(std::string_view name) const {
  const Value& v = find(name);
  if (v.kind == ParameterKind::kText) {
    throw std::logic_error("parameter '" + std::string(name) + "' is text");
  }
  return v.numbers;
}

bool ParameterValues::has_rows(std::string_view name) const {
  return find(name).has_rows;
}

const std::string& ParameterValues::text(std::string_view name) const {
  return find(name).text;
}

std::vector<std::pair<std::string, double>> ParameterValues::numbers_in_scope() const {
  if (scope_ == nullptr) return {};
  return scope_->numbers();
}

}  // namespace blockflow
