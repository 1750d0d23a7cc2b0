// Parameter expressions (muParser) over numbers and named diagram parameters.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

// Named values visible to expressions: numbers, and vectors or matrices that a block's
// vector or matrix attribute may name whole (`A="A"`) but no arithmetic may use. Evaluation
// errors are thrown as std::invalid_argument with a message fit for "...: error: <message>".
//
// A vector or matrix is written as a list ("1, 2, 3"), with rows ("0, 1; -4, -0.4"), or as
// MATLAB writes it ("[1 2 3]", "[1, 2, 3]", "[0 1; -4 -0.4]", "[0.5; 0]"): the brackets
// only spell the same shapes, so "[1 2 3]" is the list "1, 2, 3" and "[0.5; 0]" a column.
class ExpressionScope {
 public:
  // A parameter's value: a number is 1x1; a list is a column without rows.
  struct Value {
    Eigen::MatrixXd numbers;
    bool has_rows = false;  // written with ';'
  };

  ExpressionScope();
  ~ExpressionScope();
  ExpressionScope(const ExpressionScope&) = delete;
  ExpressionScope& operator=(const ExpressionScope&) = delete;

  void define(const std::string& name, double value);
  // A 1x1 value defines a number.
  void define(const std::string& name, const Value& value);
  // Defines every name `other` defines (a nested scope starts as a copy of its parent).
  void define_all(const ExpressionScope& other);
  bool defines(std::string_view name) const;
  std::vector<std::string> names() const;
  // The names that hold numbers, with their values (pi included), by name.
  std::vector<std::pair<std::string, double>> numbers() const;

  double scalar(const std::string& expression) const;
  // "a, b, c": a column vector; "" an empty one.
  Eigen::VectorXd vector(const std::string& expression) const;
  // "a, b; c, d": rows separated by ';'. `has_rows` tells whether a ';' was written.
  Eigen::MatrixXd matrix(const std::string& expression, bool* has_rows = nullptr) const;
  // A <parameter>'s value: a vector or matrix when written as one (a list, rows, brackets)
  // or naming one, else the number its expression gives.
  Value value(const std::string& expression) const;

 private:
  struct Parser;
  // The vector or matrix `expression` writes or names, if it does.
  std::optional<Value> array(std::string_view expression) const;
  // One element of the bracket literal `literal`, with the literal in its errors.
  double element_value(const std::string& element, const std::string& literal) const;
  // scalar() of a text that is not a plain number.
  double evaluate(std::string_view text) const;
  std::map<std::string, double, std::less<>> values_;
  std::map<std::string, Value, std::less<>> arrays_;  // not given to the parser
  std::unique_ptr<Parser> parser_;
};

// Splits at `separator` outside parentheses; each piece trimmed.
std::vector<std::string> split_top_level(std::string_view text, char separator);

}  // namespace blockflow

BLOCKFLOW_API_END
