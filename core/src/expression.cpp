#include "blockflow/expression.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <muParser.h>

#include "blockflow/registry.h"

namespace blockflow {

struct ExpressionScope::Parser {
  mu::Parser parser;
};

ExpressionScope::ExpressionScope() : parser_(std::make_unique<Parser>()) {
  define("pi", 3.14159265358979323846);
}

ExpressionScope::~ExpressionScope() = default;

void ExpressionScope::define(const std::string& name, double value) {
  const bool identifier =
      !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
      std::all_of(name.begin(), name.end(),
                  [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
  if (!identifier) {
    throw std::invalid_argument("'" + name +
                                "' is not a name: letters, digits and '_', not starting with a "
                                "digit");
  }
  auto [it, inserted] = values_.insert_or_assign(name, value);
  if (!inserted) return;
  try {
    // The map's nodes never move, so muParser may keep pointing at them.
    parser_->parser.DefineVar(name, &it->second);
  } catch (const mu::ParserError& e) {
    values_.erase(it);
    throw std::invalid_argument("cannot define '" + name + "': " + e.GetMsg());
  }
}

void ExpressionScope::define_all(const ExpressionScope& other) {
  for (const auto& [name, value] : other.values_) define(name, value);
}

bool ExpressionScope::defines(std::string_view name) const {
  return values_.find(name) != values_.end();
}

std::vector<std::string> ExpressionScope::names() const {
  std::vector<std::string> out;
  for (const auto& [name, value] : values_) out.push_back(name);
  return out;
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Most parameters are plain numbers; reading them directly keeps compiling large diagrams
// fast and exact.
bool parse_number(std::string_view s, double& out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end;
}

// A finite plain number, trimmed: the fast path of a vector or matrix parameter (every
// Gain), which then needs no splitting. Anything else goes the general way, with its errors.
std::optional<double> plain_number(std::string_view expression) {
  double value = 0;
  if (parse_number(trim(expression), value) && std::isfinite(value)) return value;
  return std::nullopt;
}

}  // namespace

std::vector<std::string> split_top_level(std::string_view text, char separator) {
  std::vector<std::string> parts;
  int depth = 0;
  std::size_t begin = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const bool end = i == text.size();
    const char c = end ? separator : text[i];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    // The last piece ends at the end of the text even when parentheses are unbalanced:
    // the expression parser then reports them.
    if (end || (c == separator && depth == 0)) {
      parts.emplace_back(trim(text.substr(begin, i - begin)));
      begin = i + 1;
    }
  }
  return parts;
}

double ExpressionScope::scalar(const std::string& expression) const {
  const std::string_view text = trim(expression);
  if (text.empty()) throw std::invalid_argument("empty expression");
  double value = 0;
  if (!parse_number(text, value)) {
    if (split_top_level(text, ',').size() > 1) {
      throw std::invalid_argument("expected one value, got a list: '" + expression + "'");
    }
    try {
      parser_->parser.SetExpr(std::string(text));
      value = parser_->parser.Eval();
    } catch (const mu::Parser::exception_type& e) {
      if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN) {
        throw std::invalid_argument("unknown parameter '" + e.GetToken() + "' in '" +
                                    std::string(text) + "'" + did_you_mean(e.GetToken(), names()));
      }
      throw std::invalid_argument("cannot evaluate '" + std::string(text) + "': " + e.GetMsg());
    }
  }
  if (!std::isfinite(value)) {
    throw std::invalid_argument("'" + std::string(text) + "' is not a finite number");
  }
  return value;
}

Eigen::VectorXd ExpressionScope::vector(const std::string& expression) const {
  if (trim(expression).empty()) return Eigen::VectorXd(0);  // "no value", e.g. no limit
  if (const auto value = plain_number(expression)) return Eigen::VectorXd::Constant(1, *value);
  const std::vector<std::string> parts = split_top_level(expression, ',');
  Eigen::VectorXd v(static_cast<Eigen::Index>(parts.size()));
  for (std::size_t i = 0; i < parts.size(); ++i) v[static_cast<Eigen::Index>(i)] = scalar(parts[i]);
  return v;
}

Eigen::MatrixXd ExpressionScope::matrix(const std::string& expression, bool* has_rows) const {
  if (const auto value = plain_number(expression)) {
    if (has_rows) *has_rows = false;
    return Eigen::MatrixXd::Constant(1, 1, *value);
  }
  std::vector<std::string> rows = split_top_level(expression, ';');
  const bool written_with_rows = rows.size() > 1;
  if (has_rows) *has_rows = written_with_rows;
  if (rows.size() > 1 && rows.back().empty()) rows.pop_back();  // "1, 2;" is one row
  std::vector<Eigen::VectorXd> values;
  for (const std::string& row : rows) {
    values.push_back(vector(row));
    if (written_with_rows && values.back().size() == 0) {
      throw std::invalid_argument("an empty row in the matrix '" + expression + "'");
    }
  }
  const Eigen::Index cols = values.front().size();
  for (const Eigen::VectorXd& row : values) {
    if (row.size() != cols) {
      throw std::invalid_argument("matrix rows have different lengths in '" + expression + "'");
    }
  }
  if (!written_with_rows) return values.front();  // a plain list is a column vector
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), cols);
  for (std::size_t r = 0; r < values.size(); ++r) {
    m.row(static_cast<Eigen::Index>(r)) = values[r].transpose();
  }
  return m;
}

}  // namespace blockflow
