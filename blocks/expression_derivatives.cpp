#include "expression_derivatives.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <string_view>

namespace blockflow::blocks {
namespace {

using Op = ExpressionDerivatives::Op;
using Node = ExpressionDerivatives::Node;

// Not this reading's: the list is not read, and its block gives no partials.
struct Unread {};

const std::map<std::string_view, Op>& functions() {
  static const std::map<std::string_view, Op> table = {
      {"sin", Op::kSin},     {"cos", Op::kCos},     {"tan", Op::kTan},     {"asin", Op::kAsin},
      {"acos", Op::kAcos},   {"atan", Op::kAtan},   {"sinh", Op::kSinh},   {"cosh", Op::kCosh},
      {"tanh", Op::kTanh},   {"asinh", Op::kAsinh}, {"acosh", Op::kAcosh}, {"atanh", Op::kAtanh},
      {"log", Op::kLog},     {"ln", Op::kLog},      {"log2", Op::kLog2},   {"log10", Op::kLog10},
      {"exp", Op::kExp},     {"sqrt", Op::kSqrt},   {"abs", Op::kAbs},     {"sign", Op::kSign},
      {"rint", Op::kRint},   {"min", Op::kMin},     {"max", Op::kMax},     {"sum", Op::kSum},
      {"avg", Op::kAverage}, {"atan2", Op::kAtan2},
  };
  return table;
}

bool variadic(Op op) {
  return op == Op::kMin || op == Op::kMax || op == Op::kSum || op == Op::kAverage;
}

// Recursive descent in muParser's precedence, loosest first: ?:, ||, &&, comparisons,
// + -, * / and unary signs, ^ (right to left).
class Reader {
 public:
  Reader(std::string_view text, const std::vector<std::string>& variables,
         const std::vector<std::pair<std::string, double>>& constants, std::vector<Node>& nodes,
         std::vector<int>& operands)
      : text_(text), nodes_(nodes), operands_(operands) {
    for (std::size_t k = 0; k < variables.size(); ++k) names_[variables[k]] = static_cast<int>(k);
    // muParser's own constants, then those defined after them, which replace them.
    constants_["_pi"] = 3.14159265358979323846;
    constants_["_e"] = 2.71828182845904523536;
    for (const auto& [name, value] : constants) constants_[name] = value;
  }

  std::vector<int> list() {
    std::vector<int> results{choice()};
    while (take(",")) results.push_back(choice());
    skip_space();
    if (at_ < text_.size()) throw Unread{};
    return results;
  }

 private:
  // Each level of the descent is a frame of the stack: a text nested deeper than this (a
  // hostile one, which muParser may still take) is not read.
  static constexpr int kDeepest = 200;
  struct Level {
    explicit Level(int& depth) : depth_(depth) {
      if (++depth_ > kDeepest) throw Unread{};
    }
    ~Level() { --depth_; }
    Level(const Level&) = delete;
    Level& operator=(const Level&) = delete;
    int& depth_;
  };

  int choice() {
    const Level level(depth_);
    const int condition = either();
    if (!take("?")) return condition;
    const int yes = choice();
    if (!take(":")) throw Unread{};
    const int no = choice();
    return add(Op::kChoose, {condition, yes, no});
  }
  struct Operator {
    std::string_view token;
    Op op;
  };
  // A level of left-associative operators: operand (operator operand)*. A two-character
  // operator comes before its one-character prefix ("<=" before "<").
  int level(int (Reader::*operand)(), std::initializer_list<Operator> operators) {
    int left = (this->*operand)();
    for (;;) {
      const auto taken = std::find_if(operators.begin(), operators.end(),
                                      [&](const Operator& o) { return take(o.token); });
      if (taken == operators.end()) return left;
      left = add(taken->op, {left, (this->*operand)()});
    }
  }
  int either() { return level(&Reader::both, {{"||", Op::kOr}}); }
  int both() { return level(&Reader::comparison, {{"&&", Op::kAnd}}); }
  int comparison() {
    return level(&Reader::sum, {{"<=", Op::kLessEqual},
                                {">=", Op::kGreaterEqual},
                                {"==", Op::kEqual},
                                {"!=", Op::kNotEqual},
                                {"<", Op::kLess},
                                {">", Op::kGreater}});
  }
  int sum() { return level(&Reader::product, {{"+", Op::kAdd}, {"-", Op::kSubtract}}); }
  int product() {
    return level(&Reader::signed_factor, {{"*", Op::kMultiply}, {"/", Op::kDivide}});
  }
  // A sign binds as * and / do, looser than ^: -x^2 is -(x^2).
  int signed_factor() {
    const Level level(depth_);
    if (take("-")) return add(Op::kNegate, {signed_factor()});
    if (take("+")) return signed_factor();
    return power();
  }
  // The exponent is a signed factor too: right to left (2^3^2 is 2^9, 2^-1 is 0.5).
  int power() {
    const int base = primary();
    if (!take("^")) return base;
    return add(Op::kPower, {base, signed_factor()});
  }
  int primary() {
    skip_space();
    if (take("(")) {
      const int inside = choice();
      if (!take(")")) throw Unread{};
      return inside;
    }
    if (at_ < text_.size() &&
        (std::isdigit(static_cast<unsigned char>(text_[at_])) || text_[at_] == '.')) {
      return written_number();
    }
    const std::string name = identifier();
    if (take("(")) {
      const auto f = functions().find(name);
      if (f == functions().end()) throw Unread{};
      std::vector<int> arguments{choice()};
      while (take(",")) arguments.push_back(choice());
      if (!take(")")) throw Unread{};
      const std::size_t wanted = f->second == Op::kAtan2 ? 2 : 1;
      if (!variadic(f->second) && arguments.size() != wanted) throw Unread{};
      return add(f->second, std::move(arguments));
    }
    if (const auto v = names_.find(name); v != names_.end()) return variable(v->second);
    if (const auto c = constants_.find(name); c != constants_.end()) return number(c->second);
    throw Unread{};
  }
  int written_number() {
    const std::size_t begin = at_;
    while (at_ < text_.size() &&
           (std::isdigit(static_cast<unsigned char>(text_[at_])) || text_[at_] == '.')) {
      ++at_;
    }
    if (at_ < text_.size() && (text_[at_] == 'e' || text_[at_] == 'E')) {
      std::size_t end = at_ + 1;
      if (end < text_.size() && (text_[end] == '+' || text_[end] == '-')) ++end;
      if (end < text_.size() && std::isdigit(static_cast<unsigned char>(text_[end]))) {
        at_ = end;
        while (at_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[at_]))) ++at_;
      }
    }
    const std::string written(text_.substr(begin, at_ - begin));
    char* end = nullptr;
    const double value = std::strtod(written.c_str(), &end);
    if (end != written.c_str() + written.size()) throw Unread{};
    return number(value);
  }
  std::string identifier() {
    skip_space();
    const std::size_t begin = at_;
    while (at_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[at_])) || text_[at_] == '_')) {
      ++at_;
    }
    if (at_ == begin) throw Unread{};
    return std::string(text_.substr(begin, at_ - begin));
  }

  bool take(std::string_view token) {
    skip_space();
    if (text_.substr(at_, token.size()) != token) return false;
    at_ += token.size();
    return true;
  }
  void skip_space() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  // A node of `op` over these operands (nodes already read); its index.
  int add(Op op, std::initializer_list<int> operands) {
    return add(op, std::vector<int>(operands));
  }
  int add(Op op, const std::vector<int>& operands) {
    Node node{op, 0, 0, static_cast<int>(operands_.size()), static_cast<int>(operands.size())};
    operands_.insert(operands_.end(), operands.begin(), operands.end());
    return push(node);
  }
  int number(double value) { return push({Op::kNumber, value, 0, 0, 0}); }
  int variable(int slot) { return push({Op::kVariable, 0, slot, 0, 0}); }
  int push(const Node& node) {
    nodes_.push_back(node);
    return static_cast<int>(nodes_.size()) - 1;
  }

  std::string_view text_;
  std::size_t at_ = 0;
  int depth_ = 0;
  std::vector<Node>& nodes_;
  std::vector<int>& operands_;
  std::map<std::string, int, std::less<>> names_;
  std::map<std::string, double, std::less<>> constants_;
};

// d/da of a one-operand function at a (its value f).
double slope(Op op, double a, double f) {
  switch (op) {
    case Op::kSin:
      return std::cos(a);
    case Op::kCos:
      return -std::sin(a);
    case Op::kTan:
      return 1 + f * f;
    case Op::kAsin:
      return 1 / std::sqrt(1 - a * a);
    case Op::kAcos:
      return -1 / std::sqrt(1 - a * a);
    case Op::kAtan:
      return 1 / (1 + a * a);
    case Op::kSinh:
      return std::cosh(a);
    case Op::kCosh:
      return std::sinh(a);
    case Op::kTanh:
      return 1 - f * f;
    case Op::kAsinh:
      return 1 / std::sqrt(a * a + 1);
    case Op::kAcosh:
      return 1 / std::sqrt(a * a - 1);
    case Op::kAtanh:
      return 1 / (1 - a * a);
    case Op::kLog:
      return 1 / a;
    case Op::kLog2:
      return 1 / (a * std::log(2.0));
    case Op::kLog10:
      return 1 / (a * std::log(10.0));
    case Op::kExp:
      return f;
    case Op::kSqrt:
      return 1 / (2 * f);
    case Op::kAbs:
      return a > 0 ? 1.0 : a < 0 ? -1.0 : 0.0;
    default:
      return 0;  // sign, rint: steps
  }
}

double apply(Op op, double a) {
  switch (op) {
    case Op::kSin:
      return std::sin(a);
    case Op::kCos:
      return std::cos(a);
    case Op::kTan:
      return std::tan(a);
    case Op::kAsin:
      return std::asin(a);
    case Op::kAcos:
      return std::acos(a);
    case Op::kAtan:
      return std::atan(a);
    case Op::kSinh:
      return std::sinh(a);
    case Op::kCosh:
      return std::cosh(a);
    case Op::kTanh:
      return std::tanh(a);
    case Op::kAsinh:
      return std::asinh(a);
    case Op::kAcosh:
      return std::acosh(a);
    case Op::kAtanh:
      return std::atanh(a);
    case Op::kLog:
      return std::log(a);
    case Op::kLog2:
      return std::log2(a);
    case Op::kLog10:
      return std::log10(a);
    case Op::kExp:
      return std::exp(a);
    case Op::kSqrt:
      return std::sqrt(a);
    case Op::kAbs:
      return std::abs(a);
    case Op::kSign:
      return a > 0 ? 1.0 : a < 0 ? -1.0 : 0.0;
    case Op::kRint:
      return std::rint(a);
    default:
      return 0;
  }
}

}  // namespace

std::unique_ptr<ExpressionDerivatives> ExpressionDerivatives::read(
    const std::string& text, const std::vector<std::string>& variables,
    const std::vector<std::pair<std::string, double>>& constants) {
  std::unique_ptr<ExpressionDerivatives> d(new ExpressionDerivatives());
  d->variables_ = static_cast<int>(variables.size());
  try {
    d->results_ = Reader(text, variables, constants, d->nodes_, d->operands_).list();
  } catch (const Unread&) {
    return nullptr;
  }
  const std::size_t count = d->nodes_.size();
  d->values_.resize(count);
  d->magnitudes_.resize(count);
  d->adjoints_.resize(count);
  d->varies_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Node& node = d->nodes_[i];
    bool varies = node.op == Op::kVariable;
    for (int k = 0; k < node.operand_count; ++k) {
      varies = varies || d->varies_[static_cast<std::size_t>(
                             d->operands_[static_cast<std::size_t>(node.first_operand + k)])];
    }
    d->varies_[i] = varies;
  }
  d->locals_.resize(d->operands_.size());
  return d;
}

void ExpressionDerivatives::evaluate(const double* slots, double* values, double* partials,
                                     double* magnitudes) const {
  const std::size_t n = static_cast<std::size_t>(variables_);
  // Up: each node's value and its partials by its operands.
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& node = nodes_[i];
    const int* operands = operands_.data() + node.first_operand;
    double* local = locals_.data() + node.first_operand;
    std::fill(local, local + node.operand_count, 0.0);
    auto operand = [&](std::size_t k) { return static_cast<std::size_t>(operands[k]); };
    auto value_of = [&](std::size_t k) { return values_[operand(k)]; };
    double magnitude = 0;  // but |value|, added below
    // `scale` is the value's partial by operand k.
    auto add_gradient = [&](std::size_t k, double scale) {
      if (scale == 0) return;
      magnitude += std::abs(scale) * magnitudes_[operand(k)];
      local[k] += scale;
    };
    double& value = values_[i];
    switch (node.op) {
      case Op::kNumber:
        value = node.number;
        break;
      case Op::kVariable:
        value = slots[node.variable];
        break;
      case Op::kAdd:
        value = value_of(0) + value_of(1);
        add_gradient(0, 1);
        add_gradient(1, 1);
        break;
      case Op::kSubtract:
        value = value_of(0) - value_of(1);
        add_gradient(0, 1);
        add_gradient(1, -1);
        break;
      case Op::kMultiply:
        value = value_of(0) * value_of(1);
        add_gradient(0, value_of(1));
        add_gradient(1, value_of(0));
        break;
      case Op::kDivide:
        value = value_of(0) / value_of(1);
        add_gradient(0, 1 / value_of(1));
        add_gradient(1, -value / value_of(1));
        break;
      case Op::kPower: {
        const double a = value_of(0), b = value_of(1);
        value = std::pow(a, b);
        // d(a^b) = b a^(b-1) da + a^b ln(a) db; the second only where b varies.
        add_gradient(0, b == 0 ? 0.0 : b * std::pow(a, b - 1));
        if (varies_[operand(1)]) add_gradient(1, value * std::log(a));
        break;
      }
      case Op::kAtan2: {  // atan2(a, b): the angle of (b, a)
        const double a = value_of(0), b = value_of(1), r2 = a * a + b * b;
        value = std::atan2(a, b);
        add_gradient(0, b / r2);
        add_gradient(1, -a / r2);
        break;
      }
      case Op::kNegate:
        value = -value_of(0);
        add_gradient(0, -1);
        break;
      case Op::kLess:
        value = value_of(0) < value_of(1);
        break;
      case Op::kLessEqual:
        value = value_of(0) <= value_of(1);
        break;
      case Op::kGreater:
        value = value_of(0) > value_of(1);
        break;
      case Op::kGreaterEqual:
        value = value_of(0) >= value_of(1);
        break;
      case Op::kEqual:
        value = value_of(0) == value_of(1);
        break;
      case Op::kNotEqual:
        value = value_of(0) != value_of(1);
        break;
      case Op::kAnd:
        value = value_of(0) != 0 && value_of(1) != 0;
        break;
      case Op::kOr:
        value = value_of(0) != 0 || value_of(1) != 0;
        break;
      case Op::kChoose: {
        const std::size_t chosen = value_of(0) != 0 ? 1 : 2;
        value = value_of(chosen);
        add_gradient(chosen, 1);
        break;
      }
      case Op::kMin:
      case Op::kMax: {
        std::size_t chosen = 0;
        for (std::size_t k = 1; k < static_cast<std::size_t>(node.operand_count); ++k) {
          const bool better =
              node.op == Op::kMin ? value_of(k) < value_of(chosen) : value_of(k) > value_of(chosen);
          if (better) chosen = k;
        }
        value = value_of(chosen);
        add_gradient(chosen, 1);
        break;
      }
      case Op::kSum:
      case Op::kAverage: {
        const double scale = node.op == Op::kSum ? 1.0 : 1.0 / node.operand_count;
        value = 0;
        for (std::size_t k = 0; k < static_cast<std::size_t>(node.operand_count); ++k) {
          value += value_of(k);
          add_gradient(k, scale);
        }
        value *= scale;
        break;
      }
      default: {  // a function of one operand
        const double a = value_of(0);
        value = apply(node.op, a);
        add_gradient(0, slope(node.op, a, value));
        break;
      }
    }
    magnitudes_[i] = std::abs(value) + magnitude;
  }
  // Down, expression by expression (its nodes follow the one before's): the adjoints.
  std::size_t begin = 0;
  for (std::size_t r = 0; r < results_.size(); ++r) {
    const std::size_t root = static_cast<std::size_t>(results_[r]);
    values[r] = values_[root];
    magnitudes[r] = magnitudes_[root];
    double* row = partials + r * n;
    std::fill(row, row + n, 0.0);
    std::fill(adjoints_.begin() + static_cast<std::ptrdiff_t>(begin),
              adjoints_.begin() + static_cast<std::ptrdiff_t>(root) + 1, 0.0);
    adjoints_[root] = 1;
    for (std::size_t i = root + 1; i-- > begin;) {
      const double adjoint = adjoints_[i];
      if (adjoint == 0) continue;
      const Node& node = nodes_[i];
      if (node.op == Op::kVariable) {
        row[node.variable] += adjoint;
        continue;
      }
      for (int k = node.first_operand; k < node.first_operand + node.operand_count; ++k) {
        adjoints_[static_cast<std::size_t>(operands_[static_cast<std::size_t>(k)])] +=
            adjoint * locals_[static_cast<std::size_t>(k)];
      }
    }
    begin = root + 1;
  }
}

}  // namespace blockflow::blocks
