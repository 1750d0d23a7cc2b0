// Parameter expressions (muParser) over numbers and named diagram parameters.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace blockflow {

// Named values visible to expressions. Evaluation errors are thrown as
// std::invalid_argument with a message fit for "...: error: <message>".
class ExpressionScope {
 public:
  ExpressionScope();
  ~ExpressionScope();
  ExpressionScope(const ExpressionScope&) = delete;
  ExpressionScope& operator=(const ExpressionScope&) = delete;

  void define(const std::string& name, double value);
  // Defines every name `other` defines (a nested scope starts as a copy of its parent).
  void define_all(const ExpressionScope& other);
  bool defines(std::string_view name) const;
  std::vector<std::string> names() const;

  double scalar(const std::string& expression) const;
  // "a, b, c": a column vector; "" an empty one.
  Eigen::VectorXd vector(const std::string& expression) const;
  // "a, b; c, d": rows separated by ';'. `has_rows` tells whether a ';' was written.
  Eigen::MatrixXd matrix(const std::string& expression, bool* has_rows = nullptr) const;

 private:
  struct Parser;
  std::map<std::string, double, std::less<>> values_;
  std::unique_ptr<Parser> parser_;
};

// Splits at `separator` outside parentheses; each piece trimmed.
std::vector<std::string> split_top_level(std::string_view text, char separator);

}  // namespace blockflow
