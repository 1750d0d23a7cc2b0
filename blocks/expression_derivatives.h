// Exact partial derivatives of the expression blocks' equations (Fcn, ODE), for the stiff
// solvers' Jacobian (Block::jacobian). muParser evaluates the expressions but has no
// derivative, so the text is read a second time, here, into a tree of the operations the
// blocks' expressions use (numbers, variables, constants, + - * / ^, comparisons, && ||,
// ?:, muParser's functions), and differentiated (automatic differentiation in reverse:
// each operation's value and its partials by its operands on the way up, then each
// expression's adjoints on the way down: one pass each way, however many variables). An expression
// list that uses anything else is not read, and its block gives no partials (the engine
// differentiates numerically); nor at a point where this reading's values and muParser's differ (a
// difference in reading the text would otherwise pass unseen).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace blockflow::blocks {

class ExpressionDerivatives {
 public:
  // The list in muParser's text (expressions separated by ','), over these variables (by
  // slot) and named constants; null where it uses what this reading does not know.
  static std::unique_ptr<ExpressionDerivatives> read(
      const std::string& text, const std::vector<std::string>& variables,
      const std::vector<std::pair<std::string, double>>& constants);

  int size() const { return static_cast<int>(results_.size()); }

  // Every expression's value, values[i], and its partials by the variables,
  // partials[i * variables + k], at the variables' values `slots`; and the size its rounding
  // is relative to, magnitudes[i]: |value| plus each operand's magnitude times the size of
  // the value's partial by it, so that terms which cancel keep theirs (a first-order bound:
  // another order of the same operations, muParser's, differs by a few units of it).
  void evaluate(const double* slots, double* values, double* partials, double* magnitudes) const;

  enum class Op {
    kNumber,
    kVariable,
    kAdd,
    kSubtract,
    kMultiply,
    kDivide,
    kPower,
    kNegate,
    kLess,
    kLessEqual,
    kGreater,
    kGreaterEqual,
    kEqual,
    kNotEqual,
    kAnd,
    kOr,
    kChoose,
    kSin,
    kCos,
    kTan,
    kAsin,
    kAcos,
    kAtan,
    kSinh,
    kCosh,
    kTanh,
    kAsinh,
    kAcosh,
    kAtanh,
    kLog,
    kLog2,
    kLog10,
    kExp,
    kSqrt,
    kAbs,
    kSign,
    kRint,
    kMin,
    kMax,
    kSum,
    kAverage,
    kAtan2,
  };
  // One operation; its operands come before it in nodes_.
  struct Node {
    Op op;
    double number;      // kNumber
    int variable;       // kVariable: its slot
    int first_operand;  // where its operands (nodes) start in operands_
    int operand_count;
  };

 private:
  ExpressionDerivatives() = default;
  int variables_ = 0;
  std::vector<Node> nodes_;    // each expression's after the one before's, operands first
  std::vector<int> operands_;  // every node's operands, node after node
  std::vector<int> results_;   // per expression, its node: the last of its own
  std::vector<char> varies_;   // per node: whether a variable is among its operands'
  // While evaluating (the caller holds its list's lock): per node, its value, the size its
  // rounding is relative to, and its adjoint; per operand (as operands_), the partial by it.
  mutable std::vector<double> values_, magnitudes_, adjoints_, locals_;
};

}  // namespace blockflow::blocks
