#include "logic.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include "choice.h"
#include "elementwise.h"

#include "blockflow/error.h"
#include "blockflow/text.h"

namespace blockflow::blocks {
namespace {

bool holds(Relation r, double a, double b) {
  switch (r) {
    case Relation::kEqual:
      return a == b;
    case Relation::kNotEqual:
      return a != b;
    case Relation::kLess:
      return a < b;
    case Relation::kLessEqual:
      return a <= b;
    case Relation::kGreaterEqual:
      return a >= b;
    case Relation::kGreater:
      return a > b;
  }
  return false;
}

// A count parameter: a whole number from `least` to 1e6.
int whole_count(double n, const char* name, int least) {
  if (!(n == std::floor(n) && n >= least && n <= 1e6)) {
    throw BlockError(std::string(name) + " must be a whole number >= " + std::to_string(least) +
                     " (got " + number_text(n) + ")");
  }
  return static_cast<int>(n);
}

std::string width_text(int w) {
  return std::to_string(w);
}

}  // namespace

Relation parse_relation(const std::string& text, const std::string& parameter) {
  // C's spelling of MATLAB's ~= too.
  return choice_of<Relation>(parameter, text, {"==", "~=", "<", "<=", ">=", ">"}, {{"!=", 1}});
}

// --- RelationalOperator and CompareToConstant -------------------------------------------

RelationalOperator::RelationalOperator(Relation relation, std::optional<Eigen::VectorXd> constant)
    : relation_(relation), constant_(std::move(constant)) {
  if (constant_ && constant_->size() == 0) {
    throw BlockError("constant is empty; give a number, or one per element");
  }
  if (constant_) {
    declare_input("u");
  } else {
    declare_input("u1");
    declare_input("u2");
  }
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void RelationalOperator::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  if (!constant_) {
    Block::infer_output_widths(in, out);
  } else if (in[0] != kInheritedWidth) {
    out[0] = std::max(in[0], static_cast<int>(constant_->size()));
  }
}

void RelationalOperator::configure(Configuration& config) {
  const int y = config.output_width(0);
  if (constant_) {
    const int n = static_cast<int>(constant_->size());
    if ((config.input_width(0) != 1 && config.input_width(0) != y) || (n != 1 && n != y)) {
      throw BlockError("input 'u' has width " + width_text(config.input_width(0)) +
                       ", but the constant has " + width_text(n) +
                       " elements (one of them may be a scalar, or both as wide)");
    }
  } else {
    Block::configure(config);  // each input as wide as y, or scalar
  }
  config.set_mode_count(y);           // the comparison's outcome, per element
  config.set_zero_crossing_count(y);  // u1 - u2 (u - constant)
}

void RelationalOperator::output(Context& c) const {
  const auto a = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    if (c.hold_mode()) {  // the outcome of the last major step, until the crossing is found
      y[i] = mode[i];
      continue;
    }
    const double b = constant_ ? at(*constant_, i) : at(c.input(1), i);
    y[i] = holds(relation_, at(a, i), b) ? 1.0 : 0.0;
    if (c.major_step()) mode[i] = y[i];
  }
}

void RelationalOperator::zero_crossings(Context& c, std::span<double> g) const {
  const auto a = c.input(0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const int e = static_cast<int>(i);
    g[i] = at(a, e) - (constant_ ? at(*constant_, e) : at(c.input(1), e));
  }
}

// --- LogicalOperator --------------------------------------------------------------------

LogicalOperator::LogicalOperator(Logic logic, int inputs) : logic_(logic), inputs_(inputs) {
  if (logic_ == Logic::kNot && inputs_ != 1) {
    throw BlockError("operator 'NOT' takes one input, not " + std::to_string(inputs_) +
                     " (inputs=\"" + std::to_string(inputs_) + "\")");
  }
  for (int i = 0; i < inputs_; ++i) declare_input(std::to_string(i + 1));
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void LogicalOperator::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  if (inputs_ == 1 && logic_ != Logic::kNot) {
    out[0] = 1;  // over the input's elements
    return;
  }
  Block::infer_output_widths(in, out);
}

void LogicalOperator::configure(Configuration& config) {
  if (inputs_ > 1) Block::configure(config);
}

void LogicalOperator::output(Context& c) const {
  auto y = c.output(0);
  if (logic_ == Logic::kNot) {
    const auto u = c.input(0);
    for (int i = 0; i < y.size(); ++i) y[i] = u[i] != 0 ? 0.0 : 1.0;
    return;
  }
  // One input: its elements are the operands; else input p's element i (scalars expand).
  const bool over_elements = inputs_ == 1;
  const int elements = over_elements ? 1 : static_cast<int>(y.size());
  for (int i = 0; i < elements; ++i) {
    const int operands = over_elements ? static_cast<int>(c.input(0).size()) : inputs_;
    int trues = 0;
    for (int p = 0; p < operands; ++p) {
      const double v = over_elements ? c.input(0)[p] : at(c.input(p), i);
      trues += v != 0 ? 1 : 0;
    }
    bool r = false;
    switch (logic_) {
      case Logic::kAnd:
        r = trues == operands;
        break;
      case Logic::kOr:
        r = trues > 0;
        break;
      case Logic::kXor:
        r = trues % 2 == 1;
        break;
      case Logic::kNand:
        r = trues != operands;
        break;
      case Logic::kNor:
        r = trues == 0;
        break;
      case Logic::kNot:
        break;
    }
    y[i] = r ? 1.0 : 0.0;
  }
}

// --- Switch -----------------------------------------------------------------------------

Switch::Switch(SwitchCriterion criterion, double threshold)
    : criterion_(criterion), threshold_(threshold) {
  declare_input("u1");
  declare_input("u2");
  declare_input("u3");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Switch::configure(Configuration& config) {
  Block::configure(config);                               // u1, u2, u3 each as wide as y, or scalar
  config.set_mode_count(config.input_width(1));           // the criterion, per element of u2
  config.set_zero_crossing_count(config.input_width(1));  // u2 - threshold (u2 for u2~=0)
}

bool Switch::passes(double u2) const {
  switch (criterion_) {
    case SwitchCriterion::kAtLeast:
      return u2 >= threshold_;
    case SwitchCriterion::kAbove:
      return u2 > threshold_;
    case SwitchCriterion::kNonzero:
      return u2 != 0;
  }
  return false;
}

void Switch::output(Context& c) const {
  const auto u1 = c.input(0), u2 = c.input(1), u3 = c.input(2);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    const int k = u2.size() == 1 ? 0 : i;
    bool pass = false;
    if (c.hold_mode()) {  // the choice of the last major step, until the crossing is found
      pass = mode[k] != 0;
    } else {
      pass = passes(u2[k]);
      if (c.major_step()) mode[k] = pass ? 1 : 0;
    }
    y[i] = pass ? at(u1, i) : at(u3, i);
  }
}

void Switch::zero_crossings(Context& c, std::span<double> g) const {
  const auto u2 = c.input(1);
  const double level = criterion_ == SwitchCriterion::kNonzero ? 0 : threshold_;
  for (int i = 0; i < u2.size(); ++i) g[static_cast<std::size_t>(i)] = u2[i] - level;
}

// --- MultiportSwitch --------------------------------------------------------------------

MultiportSwitch::MultiportSwitch(int inputs) : inputs_(inputs) {
  declare_input("1", 1);  // the selector
  for (int i = 1; i <= inputs_; ++i) declare_input(std::to_string(i + 1));
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void MultiportSwitch::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  Block::infer_output_widths(in.subspan(1), out);  // the widest data input
}

void MultiportSwitch::configure(Configuration& config) {
  if (config.input_width(0) != 1) {
    throw BlockError("input 1 (the selector) has width " + width_text(config.input_width(0)) +
                     "; it must be a scalar");
  }
  const int y = config.output_width(0);
  for (int p = 1; p < config.input_count(); ++p) {
    const int w = config.input_width(p);
    if (w != 1 && w != y) {
      throw BlockError("input " + std::to_string(p + 1) + " has width " + width_text(w) +
                       ", but the widest data input has " + width_text(y) +
                       "; give the data inputs one width, or scalars");
    }
  }
  config.set_mode_count(1);                     // the data input chosen, 1-based
  config.set_zero_crossing_count(inputs_ + 1);  // selector - k, k = 1 .. inputs + 1
}

void MultiportSwitch::output(Context& c) const {
  double& chosen = c.modes()[0];
  int k = 0;
  if (c.hold_mode() && chosen != 0) {  // the choice of the last major step
    k = static_cast<int>(chosen);
  } else {
    const double s = c.input_value(0);
    // Simulink's rule: a selector that is not a whole number is truncated toward zero. Out
    // of range is the user's fault at a major step; a solver's stage may overshoot it, and
    // takes the nearest data input.
    const bool in_range = s >= 1 && s < inputs_ + 1;
    if (!in_range && c.major_step()) {
      throw BlockError("input 1 (the selector) is " + number_text(s) + ", which truncates to " +
                       (std::isfinite(s) ? number_text(std::trunc(s)) : number_text(s)) +
                       "; the data inputs are numbered 1 to " + std::to_string(inputs_) +
                       " (ports 2 to " + std::to_string(inputs_ + 1) + ")");
    }
    k = in_range ? static_cast<int>(s) : s >= inputs_ + 1 ? inputs_ : 1;
    if (c.major_step()) chosen = k;
  }
  const auto u = c.input(k);
  auto y = c.output(0);
  for (int i = 0; i < y.size(); ++i) y[i] = at(u, i);
}

void MultiportSwitch::zero_crossings(Context& c, std::span<double> g) const {
  const double s = c.input_value(0);
  for (std::size_t k = 0; k < g.size(); ++k) g[k] = s - static_cast<double>(k + 1);
}

// --- Registration -----------------------------------------------------------------------

void register_logic_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  const std::string relations = "==, ~= (or !=), <, <=, >=, >; in XML write < as &lt;";
  registry.add({"RelationalOperator",
                "compares two inputs element-wise: 1 where u1 OP u2 holds, else 0",
                {{"operator", K::kText, "<=", relations}},
                {{"u1", "left operand, any width"}, {"u2", "right operand; u1's width, or scalar"}},
                {{"y", "1 or 0 per element; zero crossing at u1 = u2"}},
                [](const ParameterValues& p) {
                  return std::make_unique<RelationalOperator>(
                      parse_relation(p.text("operator"), "operator"), std::nullopt);
                },
                "u1 - u2, per element (where the comparison flips)"});
  registry.add({"CompareToConstant",
                "compares its input with a constant: 1 where u OP constant holds, else 0",
                {{"operator", K::kText, "<=", relations},
                 {"constant", K::kVector, "3", "the right operand; one, or one per element"}},
                {{"u", "any width"}},
                {{"y", "1 or 0 per element; zero crossing at u = constant"}},
                [](const ParameterValues& p) {
                  return std::make_unique<RelationalOperator>(
                      parse_relation(p.text("operator"), "operator"), p.vector("constant"));
                },
                "u - constant, per element"});
  registry.add(
      {"LogicalOperator",
       "AND, OR, NOT, XOR, NAND or NOR of its inputs (nonzero is true): 1 or 0",
       {{"operator", K::kText, "AND", "AND, OR, NOT, XOR (odd number true), NAND or NOR, any case"},
        {"inputs", K::kVector, "",
         "number of inputs: 2 by default, 1 for NOT (which takes only 1); one input with "
         "another operator combines its elements. No zero crossings, as in Simulink"}},
       {{"1, 2, ...", "one per input, equal widths or scalars"}},
       {{"y", "1 or 0 per element (one input: over its elements)"}},
       [](const ParameterValues& p) {
         const Logic logic = choice_of<Logic>("operator", p.text("operator"),
                                              {"AND", "OR", "NOT", "XOR", "NAND", "NOR"});
         const Eigen::VectorXd n = p.vector("inputs");
         if (n.size() > 1) throw BlockError("inputs is one number, the count of inputs");
         const int inputs =
             n.size() == 0 ? (logic == Logic::kNot ? 1 : 2) : whole_count(n[0], "inputs", 1);
         return std::make_unique<LogicalOperator>(logic, inputs);
       }});
  registry.add(
      {"Switch",
       "passes u1 where the criterion on u2 holds, else u3",
       {{"criterion", K::kText, "u2>=threshold",
         "when u1 passes: u2>=threshold, u2>threshold or u2~=0 (spaces, case free)"},
        {"threshold", K::kScalar, "0", "what u2 is compared with (unused by u2~=0)"}},
       {{"u1", "passed where the criterion holds; any width"},
        {"u2", "the control: scalar, or u1's width (element-wise); zero crossing at threshold"},
        {"u3", "passed elsewhere; u1's width, or scalar"}},
       {{"y", "u1 or u3, per element"}},
       [](const ParameterValues& p) {
         const auto criterion =
             choice_of<SwitchCriterion>("criterion", p.text("criterion"),
                                        {"u2>=threshold", "u2>threshold", "u2~=0"}, {{"u2!=0", 2}});
         return std::make_unique<Switch>(criterion, p.scalar("threshold"));
       },
       "u2 - threshold (u2 for u2~=0), per element of u2"});
  registry.add(
      {"MultiportSwitch",
       "passes the data input that input 1 selects, counting from 1",
       {{"inputs", K::kScalar, "3", "number of data inputs, >= 1"}},
       {{"1, 2, ...",
         "1: the selector, scalar, truncated toward zero as in Simulink; 2 .. inputs + 1: the "
         "data inputs, equal widths or scalars. A selector outside [1, inputs + 1) stops the "
         "run with an error (Simulink's default); zero crossings at its integers"}},
       {{"y", "the selected data input"}},
       [](const ParameterValues& p) {
         return std::make_unique<MultiportSwitch>(whole_count(p.scalar("inputs"), "inputs", 1));
       },
       "the selector minus each whole number 1 ... inputs + 1"});
}

}  // namespace blockflow::blocks
