// Logic and switching; all inherit their sample time from their inputs, and give doubles
// 0 (false) or 1 (true) where they decide.
//   RelationalOperator  y = u1 OP u2, OP one of == ~= < <= >= >   zero crossing at u1 = u2
//   CompareToConstant   y = u OP constant                         zero crossing at u = constant
//   LogicalOperator     y = AND, OR, XOR, NAND, NOR of its inputs, or NOT u  (nonzero = true;
//                       one input and a binary operator: over the input's elements)
//   Switch              y = u1 where the criterion on u2 holds, else u3
//                       zero crossing at u2 = threshold (u2 = 0 for u2~=0)
//   MultiportSwitch     y = the data input that input 1 selects (1-based, truncated toward
//                       zero); zero crossings at the integers 1 .. inputs + 1
// Element-wise on vectors; a scalar input expands against vector ones. Each block with a
// crossing keeps its decision in modes() and holds it while hold_mode() is true, as
// Saturation does, so that an error-controlled solver ends its step at the switch.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "blockflow/registry.h"

namespace blockflow::blocks {

enum class Relation { kEqual, kNotEqual, kLess, kLessEqual, kGreaterEqual, kGreater };

// "==", "~=" (or "!="), "<", "<=", ">=", ">", spaces around allowed; else BlockError naming
// `parameter`, with a did-you-mean.
Relation parse_relation(const std::string& text, const std::string& parameter);

// RelationalOperator (two inputs) and CompareToConstant (one input against `constant`).
class RelationalOperator final : public Block {
 public:
  // <block type="RelationalOperator" name="r" operator="&lt;="/>
  // <block type="CompareToConstant" name="c" operator=">=" constant="0.5"/>
  RelationalOperator(Relation relation, std::optional<Eigen::VectorXd> constant);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  Relation relation_;
  std::optional<Eigen::VectorXd> constant_;  // CompareToConstant's right-hand side
};

enum class Logic { kAnd, kOr, kNot, kXor, kNand, kNor };

class LogicalOperator final : public Block {
 public:
  // <block type="LogicalOperator" name="both" operator="AND" inputs="2"/>
  LogicalOperator(Logic logic, int inputs);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;

 private:
  Logic logic_;
  int inputs_;
};

enum class SwitchCriterion { kAtLeast, kAbove, kNonzero };  // u2 >= t, u2 > t, u2 ~= 0

class Switch final : public Block {
 public:
  // <block type="Switch" name="sw" criterion="u2>=threshold" threshold="0.5"/>
  Switch(SwitchCriterion criterion, double threshold);
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  bool passes(double u2) const;
  SwitchCriterion criterion_;
  double threshold_;
};

class MultiportSwitch final : public Block {
 public:
  // <block type="MultiportSwitch" name="ms" inputs="3"/>: port 1 the selector, 2..4 data
  explicit MultiportSwitch(int inputs);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void output(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  int inputs_;  // data inputs
};

void register_logic_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
