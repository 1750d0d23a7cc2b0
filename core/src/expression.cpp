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

namespace {

void check_name(const std::string& name) {
  const bool identifier =
      !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
      std::all_of(name.begin(), name.end(),
                  [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
  if (!identifier) {
    throw std::invalid_argument("'" + name +
                                "' is not a name: letters, digits and '_', not starting with a "
                                "digit");
  }
}

// "a 2x2 matrix", "a vector of 3": for messages.
std::string shape_of(const ExpressionScope::Value& v) {
  if (!v.has_rows) return "a vector of " + std::to_string(v.numbers.rows());
  return "a " + std::to_string(v.numbers.rows()) + "x" + std::to_string(v.numbers.cols()) +
         " matrix";
}

}  // namespace

void ExpressionScope::define(const std::string& name, double value) {
  check_name(name);
  arrays_.erase(name);  // a subsystem's number may hide an outer matrix of the same name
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

void ExpressionScope::define(const std::string& name, const Value& value) {
  if (value.numbers.size() == 1) return define(name, value.numbers(0, 0));  // "[5;]" too
  check_name(name);
  if (values_.erase(name) > 0) parser_->parser.RemoveVar(name);
  arrays_.insert_or_assign(name, value);
}

void ExpressionScope::define_all(const ExpressionScope& other) {
  for (const auto& [name, value] : other.values_) define(name, value);
  for (const auto& [name, value] : other.arrays_) define(name, value);
}

bool ExpressionScope::defines(std::string_view name) const {
  return values_.find(name) != values_.end() || arrays_.find(name) != arrays_.end();
}

std::vector<std::pair<std::string, double>> ExpressionScope::numbers() const {
  return {values_.begin(), values_.end()};
}

std::vector<std::string> ExpressionScope::names() const {
  std::vector<std::string> out;
  for (const auto& [name, value] : values_) out.push_back(name);
  for (const auto& [name, value] : arrays_) out.push_back(name);
  std::sort(out.begin(), out.end());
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

namespace {

bool is_space(char c) {
  return std::isspace(static_cast<unsigned char>(c)) != 0;
}

// The rows of a bracket literal's inside: split at ';' and at line ends (as MATLAB does),
// outside parentheses; blank rows dropped. `has_rows`: a ';' was written, or rows were.
std::vector<std::string_view> literal_rows(std::string_view inside, bool& has_rows) {
  std::vector<std::string_view> rows;
  int depth = 0;
  std::size_t begin = 0;
  has_rows = false;
  for (std::size_t i = 0; i <= inside.size(); ++i) {
    const char c = i == inside.size() ? ';' : inside[i];
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (depth != 0 || (c != ';' && c != '\n')) continue;
    if (c == ';' && i < inside.size()) has_rows = true;
    const std::string_view row = trim(inside.substr(begin, i - begin));
    if (!row.empty()) rows.push_back(row);
    begin = i + 1;
  }
  if (rows.size() > 1) has_rows = true;
  return rows;
}

// The characters of muParser's binary operators (and its a ? b : c).
constexpr std::string_view kOperators = "+-*/^<>=&|!?:";

// The elements of one row, separated by commas or, as in MATLAB, by spaces between two
// operands: "1 -2" is two elements and "1 - 2" one; "a*2 b" two.
std::vector<std::string> literal_elements(std::string_view row) {
  std::vector<std::string> elements(1);
  int depth = 0;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const char c = row[i];
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (depth == 0 && c == ',') {
      elements.emplace_back();
      continue;
    }
    if (depth != 0 || !is_space(c)) {
      elements.back() += c;
      continue;
    }
    std::size_t next = i;
    while (next < row.size() && is_space(row[next])) ++next;
    i = next - 1;
    const std::string& element = elements.back();
    if (element.empty() || next == row.size() || row[next] == ',') continue;
    const char before = element.back(), after = row[next];
    const bool unary =
        (after == '+' || after == '-') && next + 1 < row.size() && !is_space(row[next + 1]);
    const bool operand_ends = before != '(' && kOperators.find(before) == std::string::npos;
    const bool operand_starts =
        unary || (after != ')' && kOperators.find(after) == std::string::npos);
    if (operand_ends && operand_starts) {
      elements.emplace_back();
    } else {
      elements.back() += ' ';
    }
  }
  return elements;
}

}  // namespace

double ExpressionScope::element_value(const std::string& element,
                                      const std::string& literal) const {
  const std::string_view text = trim(element);
  if (text.empty()) throw std::invalid_argument("an empty element in '" + literal + "'");
  if (const auto named = arrays_.find(text); named != arrays_.end()) {
    throw std::invalid_argument("brackets do not join vectors or matrices: '" + std::string(text) +
                                "' in '" + literal + "' is " + shape_of(named->second));
  }
  if (text.find(':') != std::string_view::npos && text.find('?') == std::string_view::npos) {
    throw std::invalid_argument("ranges (a:step:b) are not supported: write the elements, not '" +
                                literal + "'");
  }
  try {
    return scalar(element);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (in '" + literal + "')");
  }
}

std::optional<ExpressionScope::Value> ExpressionScope::array(std::string_view expression) const {
  const std::string_view text = trim(expression);
  if (text.empty() || text.front() != '[') {
    auto named = arrays_.find(text);
    if (named == arrays_.end()) return std::nullopt;
    return named->second;
  }
  const std::string written(text);
  if (text.back() != ']') {
    if (text.back() == '\'') {
      throw std::invalid_argument(
          "transposing (') is not supported: write a column with ';', as [1; 2; 3], not '" +
          written + "'");
    }
    throw std::invalid_argument(
        "a vector or matrix in brackets stands alone, without arithmetic: '" + written + "'");
  }
  const std::string_view inside = text.substr(1, text.size() - 2);
  if (inside.find_first_of("[]") != std::string_view::npos) {
    throw std::invalid_argument(
        "one vector or matrix in one pair of brackets, without arithmetic, brackets inside or "
        "joining: write '[1 2; 3 4]', not '" +
        written + "'");
  }
  int depth = 0;
  for (const char c : inside) {
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (depth < 0) break;
  }
  if (depth != 0) throw std::invalid_argument("unbalanced parentheses in '" + written + "'");
  Value value;
  const std::vector<std::string_view> rows = literal_rows(inside, value.has_rows);
  std::vector<std::vector<double>> numbers;
  for (const std::string_view row : rows) {
    numbers.emplace_back();
    for (const std::string& element : literal_elements(row)) {
      numbers.back().push_back(element_value(element, written));
    }
    if (numbers.back().size() != numbers.front().size()) {
      throw std::invalid_argument("matrix rows have different lengths in '" + written + "'");
    }
  }
  const Eigen::Index cols = rows.empty() ? 0 : static_cast<Eigen::Index>(numbers[0].size());
  if (!value.has_rows) {
    value.numbers =
        Eigen::Map<const Eigen::VectorXd>(rows.empty() ? nullptr : numbers[0].data(), cols);
    return value;
  }
  value.numbers.resize(static_cast<Eigen::Index>(rows.size()), cols);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) {
      value.numbers(static_cast<Eigen::Index>(r), c) = numbers[r][static_cast<std::size_t>(c)];
    }
  }
  return value;
}

ExpressionScope::Value ExpressionScope::value(const std::string& expression) const {
  if (std::optional<Value> written = array(expression)) return *written;
  const bool list =
      split_top_level(expression, ',').size() > 1 || split_top_level(expression, ';').size() > 1;
  if (!list) return {Eigen::MatrixXd::Constant(1, 1, scalar(expression)), false};
  Value v;
  v.numbers = matrix(expression, &v.has_rows);
  return v;
}

double ExpressionScope::scalar(const std::string& expression) const {
  const std::string_view text = trim(expression);
  if (text.empty()) throw std::invalid_argument("empty expression");
  double value = 0;
  if (!parse_number(text, value)) value = evaluate(text);
  if (!std::isfinite(value)) {
    throw std::invalid_argument("'" + std::string(text) + "' is not a finite number");
  }
  return value;
}

double ExpressionScope::evaluate(std::string_view text) const {
  if (const std::optional<Value> written = array(text)) {
    if (written->numbers.size() != 1) {
      throw std::invalid_argument("expected one value, got " + shape_of(*written) + ": '" +
                                  std::string(text) + "'");
    }
    return written->numbers(0, 0);  // "[2]"
  }
  if (split_top_level(text, ',').size() > 1) {
    throw std::invalid_argument("expected one value, got a list: '" + std::string(text) + "'");
  }
  try {
    parser_->parser.SetExpr(std::string(text));
    return parser_->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    if (e.GetCode() != mu::ecUNASSIGNABLE_TOKEN) {
      throw std::invalid_argument("cannot evaluate '" + std::string(text) + "': " + e.GetMsg());
    }
    if (auto named = arrays_.find(e.GetToken()); named != arrays_.end()) {
      throw std::invalid_argument("'" + e.GetToken() + "' is " + shape_of(named->second) +
                                  ": arithmetic is for numbers only, and '" + std::string(text) +
                                  "' uses it in some; an attribute that takes a vector or " +
                                  "matrix may name it alone");
    }
    throw std::invalid_argument("unknown parameter '" + e.GetToken() + "' in '" +
                                std::string(text) + "'" + did_you_mean(e.GetToken(), names()));
  }
}

Eigen::VectorXd ExpressionScope::vector(const std::string& expression) const {
  if (trim(expression).empty()) return Eigen::VectorXd(0);  // "no value", e.g. no limit
  if (const auto value = plain_number(expression)) return Eigen::VectorXd::Constant(1, *value);
  if (const std::optional<Value> written = array(expression)) {
    const Eigen::MatrixXd& m = written->numbers;
    if (m.rows() > 1 && m.cols() > 1) {
      throw std::invalid_argument("expected a vector, got " + shape_of(*written) + ": '" +
                                  std::string(trim(expression)) + "'");
    }
    return m.reshaped();  // a row or a column alike
  }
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
  if (std::optional<Value> written = array(expression)) {
    if (has_rows) *has_rows = written->has_rows;
    return std::move(written->numbers);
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
