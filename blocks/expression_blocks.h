// Expression blocks (issue #21): a block's equations written as text, read by muParser.
//   Fcn   y = f(u): one expression per output element, of u1, u2, ...
//   ODE   x' = f(x, u, t), y = g(x, u, t): a nonlinear continuous system as equations
//         (Drake's SymbolicVectorSystem, PathSim's ODE), a plant without C++
//
// How the expressions name their inputs, the same for both blocks:
//   inputs="1"   one input port `u`, of any width: its elements are u1, u2, ... (u is u1)
//   inputs="n"   n >= 2 scalar input ports `u1` ... `un`: each is its own name
//   inputs="0"   none (an ODE only)
// An ODE's states are x1 ... xn and the time is t. A list of expressions is separated by
// ';' or ',' outside parentheses (min(u1, u2) is one expression). Each list is compiled
// once, when the block is built, to muParser's bytecode; its variables are bound to the
// list's own slots, so an evaluation copies the values it names into them and runs the
// bytecode.
//
// The expressions may also name the numbers of the diagram's parameters where the block
// stands (ParameterValues::numbers_in_scope: `constants` below), fixed when it is built, so
// that a --set or a sweep's --vary reaches inside them; a vector or matrix parameter cannot
// be named (arithmetic is for numbers).
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "blockflow/registry.h"

namespace blockflow::blocks {

class ExpressionDerivatives;

// What a block's expressions may name.
struct ExpressionNames {
  int inputs = 0;     // the `inputs` rule above
  int states = 0;     // x1 ... x<states>
  bool time = false;  // t
  std::string block;  // "Fcn", "ODE": for messages
};

// A variable an expression list names: where its slot's value comes from at an evaluation.
struct ExpressionVariable {
  enum class Source { kInput, kState, kTime };
  std::string name;
  Source source = Source::kInput;
  int port = 0;     // kInput
  int element = 0;  // of the input port, or of the state
};

// A list of expressions compiled once. Throws BlockError naming `parameter` when the text
// does not parse, names something unknown, or assigns.
class ExpressionList {
 public:
  ExpressionList(std::string parameter, const std::string& text, const ExpressionNames& names,
                 const std::vector<std::pair<std::string, double>>& constants = {});
  ~ExpressionList();
  ExpressionList(const ExpressionList&) = delete;  // muParser holds its slots' addresses
  ExpressionList& operator=(const ExpressionList&) = delete;

  int size() const { return size_; }
  // The variables named, each once, in slot order.
  const std::vector<ExpressionVariable>& variables() const { return variables_; }
  bool reads_input(int port) const;
  // The largest element (0-based) of input `port` named, or -1.
  int highest_element(int port) const;
  // The parameter's name and its text, for messages.
  const std::string& parameter() const { return parameter_; }
  const std::string& text() const { return text_; }

  // Every expression at the context's inputs, state and time, into out[0 .. size()).
  void evaluate(const Context& c, double* out) const;
  // Every expression's partial derivative by each variable but t, at the context's values,
  // into partials[i * variables().size() + k] (0 for t), exact (expression_derivatives.h).
  // False where the text was not read for its derivatives, where that reading's values
  // differ from muParser's, or where a partial is not finite (sqrt's at 0): the engine
  // then differentiates numerically.
  bool differentiate(const Context& c, std::vector<double>& partials) const;
  // The partials of differentiate() added to `jacobian`: as an output's (port 0) or, with
  // `derivatives`, as the derivatives'.
  bool add_partials(const Context& c, BlockJacobian& jacobian, bool derivatives) const;

 private:
  struct Parser;
  // The variables' values from the context into the parser's slots; the expressions at the
  // slots' values. Under the lock.
  void load_slots(const Context& c) const;
  void evaluate_slots(double* out) const;
  std::string parameter_, text_;
  int size_ = 0;
  std::vector<ExpressionVariable> variables_;
  std::unique_ptr<Parser> parser_;
  // The same text read for its derivatives; null where it could not be.
  std::unique_ptr<ExpressionDerivatives> derivatives_;
  // The run-time methods are const and a compiled model may run on several threads at
  // once (docs/writing-blocks.md), but muParser's bytecode reads its variables from fixed
  // addresses and evaluates on the parser's own stack: both are this list's and change at
  // each evaluation, so they are mutable (inside parser_) and an evaluation holds the lock.
  // It is uncontended unless two runs of one compiled model evaluate this block at once.
  mutable std::mutex evaluating_;
};

// y = f(u): one expression per element of y.
class Fcn final : public Block {
 public:
  // <block type="Fcn" name="f" expression="sin(u1)*u2 + 2" inputs="2"/>
  Fcn(const std::string& expression, int inputs,
      const std::vector<std::pair<std::string, double>>& constants = {});
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;
  const ExpressionList& expressions() const { return expressions_; }

 private:
  ExpressionList expressions_;
};

// x' = f(x, u, t), y = g(x, u, t) (y = x when no outputs are written).
class ODE final : public Block {
 public:
  // <block type="ODE" name="p" states="2" initial="1, 0" derivatives="x2; -x1"/>
  ODE(int states, const Eigen::VectorXd& initial, const std::string& derivatives,
      const std::string& outputs, int inputs,
      const std::vector<std::pair<std::string, double>>& constants = {});
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  void output(Context& c) const override;
  void derivatives(Context& c) const override;
  bool jacobian(const Context& c, BlockJacobian& jacobian) const override;

 private:
  Eigen::VectorXd initial_;
  ExpressionList derivatives_;
  std::unique_ptr<ExpressionList> outputs_;  // null: y = x, a state output
};

void register_expression_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
