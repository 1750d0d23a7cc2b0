#include "expression_blocks.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include <muParser.h>

#include "blockflow/error.h"
#include "blockflow/text.h"
#include "expression_derivatives.h"

namespace blockflow::blocks {

struct ExpressionList::Parser {
  mu::Parser parser;
  // One per variable, in variables_' order; muParser holds their addresses, so the vector
  // is sized once, before they are bound, and never again.
  std::vector<double> slots;
  // differentiate()'s, per expression: the second reading's values and magnitudes, and
  // muParser's values (kept: a stiff solver asks at every step).
  std::vector<double> derived, magnitudes, values;
};

namespace {

// The 1-based index of "u3" for prefix 'u', or none ("u", "u0", "u03", "ux": none).
std::optional<int> numbered(const std::string& name, char prefix) {
  if (name.size() < 2 || name[0] != prefix || name[1] == '0' || name.size() > 9) {
    return std::nullopt;
  }
  int n = 0;
  for (std::size_t i = 1; i < name.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return std::nullopt;
    n = 10 * n + (name[i] - '0');
  }
  return n;
}

// "u3" (appended: g++ 12 warns, wrongly, on "u" + std::to_string(3)).
std::string numbered_name(char prefix, int k) {
  std::string name(1, prefix);
  name += std::to_string(k);
  return name;
}

// "x1", "x1, x2", "x1 ... x5".
std::string range_text(char prefix, int n) {
  const std::string p(1, prefix);
  if (n == 1) return p + "1";
  if (n == 2) return p + "1, " + p + "2";
  return p + "1 ... " + p + std::to_string(n);
}

// "(a Fcn's expressions name u1, u2, the diagram's parameters, pi and numbers)"
std::string what_names(const ExpressionNames& names) {
  std::vector<std::string> parts;
  if (names.states > 0) parts.push_back(range_text('x', names.states));
  if (names.inputs == 1) parts.push_back("u1, u2, ... (the elements of u; u for u1)");
  if (names.inputs >= 2) parts.push_back(range_text('u', names.inputs));
  if (names.time) parts.push_back("t");
  parts.push_back("the diagram's parameters");
  parts.push_back("pi");
  const std::string article = names.block == "ODE" ? "an " : "a ";
  return " (" + article + names.block + "'s expressions name " + join(parts, ", ") +
         " and numbers)";
}

// The names a misspelling may have meant.
std::vector<std::string> candidates(const ExpressionNames& names) {
  std::vector<std::string> all;
  for (int i = 1; i <= std::min(names.states, 100); ++i) all.push_back(numbered_name('x', i));
  if (names.inputs == 1) all.push_back("u");
  const int u = names.inputs == 1 ? 9 : std::min(names.inputs, 100);
  for (int i = 1; i <= u; ++i) all.push_back(numbered_name('u', i));
  if (names.time) all.push_back("t");
  all.push_back("pi");
  return all;
}

// A fault in the expressions of `parameter`: reported at its attribute's line.
BlockError parameter_error(const std::string& parameter, const std::string& message) {
  return BlockError("parameter '" + parameter + "': " + message, parameter);
}

// Where `name` comes from, or none when the block does not know it.
std::optional<ExpressionVariable> classify(const std::string& name, const ExpressionNames& names,
                                           const std::string& parameter, const std::string& text) {
  using Source = ExpressionVariable::Source;
  const auto out_of_range = [&](const std::string& what) {
    return parameter_error(parameter, "'" + name + "' in '" + text + "': " + what);
  };
  if (name == "t" && names.time) return ExpressionVariable{name, Source::kTime, 0, 0};
  if (name == "u" && names.inputs == 1) return ExpressionVariable{name, Source::kInput, 0, 0};
  if (const std::optional<int> k = numbered(name, 'u'); k && names.inputs > 0) {
    if (names.inputs == 1) return ExpressionVariable{name, Source::kInput, 0, *k - 1};
    if (*k > names.inputs) {
      throw out_of_range("the block has " + std::to_string(names.inputs) + " inputs (" +
                         range_text('u', names.inputs) + ")");
    }
    return ExpressionVariable{name, Source::kInput, *k - 1, 0};
  }
  if (const std::optional<int> k = numbered(name, 'x'); k && names.states > 0) {
    if (*k > names.states) {
      throw out_of_range("the block has " + std::to_string(names.states) +
                         (names.states == 1 ? " state (" : " states (") +
                         range_text('x', names.states) + ")");
    }
    return ExpressionVariable{name, Source::kState, 0, *k - 1};
  }
  return std::nullopt;
}

// The text with each ';' outside parentheses made muParser's ',', in place (so that the
// positions muParser's messages give are the written text's); `count`: the expressions.
std::string muparser_text(const std::string& parameter, const std::string& text, int& count) {
  std::string out = text;
  int depth = 0;
  std::size_t begin = 0;
  count = 0;
  for (std::size_t i = 0; i <= out.size(); ++i) {
    const char c = i == out.size() ? ',' : out[i];
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (depth != 0 || (c != ',' && c != ';')) continue;
    if (i < out.size()) out[i] = ',';
    ++count;
    const bool blank = std::all_of(out.begin() + static_cast<std::ptrdiff_t>(begin),
                                   out.begin() + static_cast<std::ptrdiff_t>(i), [](char ch) {
                                     return std::isspace(static_cast<unsigned char>(ch));
                                   });
    if (blank) {
      throw parameter_error(parameter,
                            "expression " + std::to_string(count) + " of '" + text + "' is empty");
    }
    begin = i + 1;
  }
  // muParser's assignments (=, +=, ...) would write the variables' slots: not allowed.
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i] != '=') continue;
    if (i + 1 < out.size() && out[i + 1] == '=') {
      ++i;  // ==
      continue;
    }
    if (i > 0 && (out[i - 1] == '<' || out[i - 1] == '>' || out[i - 1] == '!')) continue;
    throw parameter_error(
        parameter, "'" + text +
                       "' assigns with '='; an expression only computes a value (compare with "
                       "'==')");
  }
  return out;
}

}  // namespace

ExpressionList::ExpressionList(std::string parameter, const std::string& text,
                               const ExpressionNames& names,
                               const std::vector<std::pair<std::string, double>>& constants)
    : parameter_(std::move(parameter)), text_(text), parser_(std::make_unique<Parser>()) {
  const std::string written = muparser_text(parameter_, text_, size_);
  mu::Parser& p = parser_->parser;
  try {
    p.DefineConst("pi", 3.14159265358979323846);
    for (const auto& [name, value] : constants) p.DefineConst(name, value);
    p.SetExpr(written);
    // Parsed with every name allowed: the syntax is checked, and the names are learnt.
    std::vector<std::string> used;
    for (const auto& [name, address] : p.GetUsedVar()) used.push_back(name);
    for (const std::string& name : used) {
      std::optional<ExpressionVariable> v = classify(name, names, parameter_, text_);
      if (!v) {
        throw parameter_error(parameter_, "unknown name '" + name + "' in '" + text_ + "'" +
                                              did_you_mean(name, candidates(names)) +
                                              what_names(names));
      }
      variables_.push_back(std::move(*v));
    }
    parser_->slots.assign(variables_.size(), 0.0);
    for (std::size_t k = 0; k < variables_.size(); ++k) {
      p.DefineVar(variables_[k].name, &parser_->slots[k]);
    }
    int results = 0;
    p.Eval(results);  // compiles the bytecode, which every later call runs
    if (results != size_) {
      throw parameter_error(parameter_, "'" + text_ + "' gives " + std::to_string(results) +
                                            " values, but is written as " + std::to_string(size_) +
                                            " expressions");
    }
    std::vector<std::string> slot_names;
    for (const ExpressionVariable& v : variables_) slot_names.push_back(v.name);
    // As defined above: pi, then the constants.
    std::vector<std::pair<std::string, double>> named{{"pi", 3.14159265358979323846}};
    named.insert(named.end(), constants.begin(), constants.end());
    derivatives_ = ExpressionDerivatives::read(written, slot_names, named);
    if (derivatives_ && derivatives_->size() != size_) derivatives_.reset();
  } catch (const mu::ParserError& e) {
    throw parameter_error(parameter_, "cannot read '" + text_ + "': " + e.GetMsg());
  }
}

ExpressionList::~ExpressionList() = default;

bool ExpressionList::reads_input(int port) const {
  return std::any_of(variables_.begin(), variables_.end(), [port](const ExpressionVariable& v) {
    return v.source == ExpressionVariable::Source::kInput && v.port == port;
  });
}

int ExpressionList::highest_element(int port) const {
  int highest = -1;
  for (const ExpressionVariable& v : variables_) {
    if (v.source == ExpressionVariable::Source::kInput && v.port == port) {
      highest = std::max(highest, v.element);
    }
  }
  return highest;
}

void ExpressionList::load_slots(const Context& c) const {
  using Source = ExpressionVariable::Source;
  double* slot = parser_->slots.data();
  for (const ExpressionVariable& v : variables_) {
    switch (v.source) {
      case Source::kInput:
        *slot++ = c.input(v.port)[v.element];
        break;
      case Source::kState:
        *slot++ = c.continuous_state()[v.element];
        break;
      case Source::kTime:
        *slot++ = c.time();
        break;
    }
  }
}

void ExpressionList::evaluate_slots(double* out) const {
  if (size_ == 1) {
    out[0] = parser_->parser.Eval();
    return;
  }
  int results = 0;
  const double* values = parser_->parser.Eval(results);
  std::copy(values, values + size_, out);
}

void ExpressionList::evaluate(const Context& c, double* out) const {
  const std::lock_guard lock(evaluating_);
  load_slots(c);
  evaluate_slots(out);
}

bool ExpressionList::differentiate(const Context& c, std::vector<double>& partials) const {
  if (!derivatives_) return false;
  const std::size_t count = variables_.size();
  partials.resize(static_cast<std::size_t>(size_) * count);
  const std::lock_guard lock(evaluating_);
  std::vector<double>& derived = parser_->derived;
  std::vector<double>& values = parser_->values;
  std::vector<double>& magnitudes = parser_->magnitudes;
  derived.resize(static_cast<std::size_t>(size_));
  values.resize(derived.size());
  magnitudes.resize(derived.size());
  load_slots(c);
  derivatives_->evaluate(parser_->slots.data(), derived.data(), partials.data(), magnitudes.data());
  evaluate_slots(values.data());
  // Where this reading of the text and muParser's agree (to their rounding), its partials
  // hold.
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(std::abs(derived[i] - values[i]) <= 1e-9 * magnitudes[i])) return false;
  }
  for (std::size_t k = 0; k < count; ++k) {
    for (int i = 0; i < size_; ++i) {
      double& d = partials[static_cast<std::size_t>(i) * count + k];
      if (variables_[k].source == ExpressionVariable::Source::kTime) d = 0;  // not a state
      if (!std::isfinite(d)) return false;
    }
  }
  return true;
}

bool ExpressionList::add_partials(const Context& c, BlockJacobian& jacobian,
                                  bool derivatives) const {
  thread_local std::vector<double> partials;
  if (!differentiate(c, partials)) return false;
  const std::size_t count = variables_.size();
  for (int i = 0; i < size_; ++i) {
    for (std::size_t k = 0; k < count; ++k) {
      const double d = partials[static_cast<std::size_t>(i) * count + k];
      const ExpressionVariable& v = variables_[k];
      if (d == 0) continue;  // t's among them: differentiate() gives 0 for it
      const bool state = v.source == ExpressionVariable::Source::kState;
      if (derivatives && state) jacobian.derivative_by_state(i, v.element, d);
      if (derivatives && !state) jacobian.derivative_by_input(i, v.port, v.element, d);
      if (!derivatives && state) jacobian.output_by_state(0, i, v.element, d);
      if (!derivatives && !state) jacobian.output_by_input(0, i, v.port, v.element, d);
    }
  }
  return true;
}

namespace {

// A whole number of at least `least` (and at most kMaxPorts): ports or states.
int count_of(double value, const char* parameter, int least) {
  if (!(value >= least && value <= kMaxPorts && value == std::floor(value))) {
    throw BlockError(std::string(parameter) + " is " + number_text(value) +
                     "; it must be a whole number from " + std::to_string(least) + " to " +
                     std::to_string(kMaxPorts));
  }
  return static_cast<int>(value);
}

// The input ports of the `inputs` rule, each direct only when `direct(port)`.
template <typename Declare, typename Direct>
void declare_inputs(int inputs, Declare declare, Direct direct) {
  const auto feedthrough = [&](int port) {
    return direct(port) ? Feedthrough::kDirect : Feedthrough::kNone;
  };
  if (inputs == 1) {
    declare("u", kInheritedWidth, feedthrough(0));
    return;
  }
  for (int i = 0; i < inputs; ++i) declare(numbered_name('u', i + 1), 1, feedthrough(i));
}

// With one input u: every element named must be there.
void check_elements(const ExpressionList& list, const Configuration& config) {
  const int highest = list.highest_element(0);
  if (highest < config.input_width(0)) return;
  const int width = config.input_width(0);
  throw BlockError("parameter '" + list.parameter() + "' names u" + std::to_string(highest + 1) +
                       ", but input 'u' has " + std::to_string(width) +
                       (width == 1 ? " element" : " elements"),
                   list.parameter());
}

}  // namespace

// --- Fcn --------------------------------------------------------------------------------

Fcn::Fcn(const std::string& expression, int inputs,
         const std::vector<std::pair<std::string, double>>& constants)
    : expressions_("expression", expression, {inputs, 0, false, "Fcn"}, constants) {
  declare_inputs(
      inputs, [this](std::string name, int width, Feedthrough f) { declare_input(name, width, f); },
      [this](int port) { return expressions_.reads_input(port); });
  declare_output("y", expressions_.size());
  declare_sample_time(SampleTime::inherited());
}

void Fcn::configure(Configuration& config) {
  if (inputs().size() == 1) check_elements(expressions_, config);
  config.set_supplies_jacobian();
}

bool Fcn::jacobian(const Context& c, BlockJacobian& jacobian) const {
  return expressions_.add_partials(c, jacobian, false);
}

void Fcn::output(Context& c) const {
  expressions_.evaluate(c, c.output(0).data());
}

// --- ODE --------------------------------------------------------------------------------

namespace {

ExpressionNames ode_names(int states, int inputs) {
  return {inputs, states, true, "ODE"};
}

bool blank(const std::string& text) {
  return std::all_of(text.begin(), text.end(),
                     [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

}  // namespace

ODE::ODE(int states, const Eigen::VectorXd& initial, const std::string& derivatives,
         const std::string& outputs, int inputs,
         const std::vector<std::pair<std::string, double>>& constants)
    : derivatives_("derivatives", derivatives, ode_names(states, inputs), constants) {
  if (derivatives_.size() != states) {
    throw BlockError("derivatives has " + std::to_string(derivatives_.size()) +
                         (derivatives_.size() == 1 ? " expression" : " expressions") +
                         ", but the block has " + std::to_string(states) +
                         (states == 1 ? " state" : " states") +
                         ": give one per state, separated by ';'",
                     "derivatives");
  }
  if (initial.size() == 1) {
    initial_ = Eigen::VectorXd::Constant(states, initial[0]);
  } else if (initial.size() == states) {
    initial_ = initial;
  } else {
    throw BlockError("initial has " + std::to_string(initial.size()) +
                         " elements, but the block has " + std::to_string(states) +
                         " states: give one value, or " + std::to_string(states),
                     "initial");
  }
  if (!blank(outputs)) {
    outputs_ =
        std::make_unique<ExpressionList>("outputs", outputs, ode_names(states, inputs), constants);
  }
  declare_inputs(
      inputs, [this](std::string name, int width, Feedthrough f) { declare_input(name, width, f); },
      [this](int port) { return outputs_ != nullptr && outputs_->reads_input(port); });
  if (outputs_) {
    declare_output("y", outputs_->size());
  } else {
    declare_state_output("y", 0, states);
  }
  declare_sample_time(SampleTime::continuous());
}

void ODE::configure(Configuration& config) {
  config.set_continuous_state_size(static_cast<int>(initial_.size()));
  config.set_supplies_jacobian();
  if (inputs().size() != 1) return;
  check_elements(derivatives_, config);
  if (outputs_) check_elements(*outputs_, config);
}

void ODE::initialize(InitialContext& c) const {
  c.continuous_state() = initial_;
}

void ODE::output(Context& c) const {
  if (outputs_) outputs_->evaluate(c, c.output(0).data());
}

void ODE::derivatives(Context& c) const {
  derivatives_.evaluate(c, c.derivatives().data());
}

bool ODE::jacobian(const Context& c, BlockJacobian& jacobian) const {
  return derivatives_.add_partials(c, jacobian, true) &&
         (!outputs_ || outputs_->add_partials(c, jacobian, false));
}

// --- Spec sheets ------------------------------------------------------------------------

namespace {

const char* kInputsRule =
    "1: one input u, of any width, its elements u1, u2, ... (u for u1); n >= 2: n scalar "
    "inputs u1 ... un";

// The numbers of the block's scope, as constants of its expressions; a parameter named like
// one of the block's own variables (u, u2, x1, t) is hidden by it.
std::vector<std::pair<std::string, double>> scope_constants(const ParameterValues& p) {
  std::vector<std::pair<std::string, double>> constants;
  for (auto& [name, value] : p.numbers_in_scope()) {
    const bool numbered = name.size() > 1 && (name[0] == 'u' || name[0] == 'x') &&
                          name.find_first_not_of("0123456789", 1) == std::string::npos;
    if (name == "u" || name == "t" || name == "pi" || numbered) continue;
    constants.emplace_back(name, value);
  }
  return constants;
}

BlockType fcn_type() {
  using K = ParameterKind;
  return {"Fcn",
          "y = f(u1, u2, ...): one muParser expression per element of y, of the inputs and the "
          "diagram's parameters",
          {{"expression", K::kText, "u1",
            "y's elements, separated by ';' or ',': sin(u1)*u2 + 2; pi*u1"},
           {"inputs", K::kScalar, "1", kInputsRule}},
          {{"u",
            "any width (inputs=\"1\"), or u1 ... un, scalars; direct feedthrough only "
            "from an input the expression names"}},
          {{"y", "one element per expression"}},
          [](const ParameterValues& p) {
            return std::make_unique<Fcn>(p.text("expression"),
                                         count_of(p.scalar("inputs"), "inputs", 1),
                                         scope_constants(p));
          }};
}

BlockType ode_type() {
  using K = ParameterKind;
  return {"ODE",
          "x' = f(x, u, t), y = g(x, u, t): a nonlinear continuous system written as muParser "
          "expressions of x1 ... xn, the inputs, t and the diagram's parameters",
          {{"states", K::kScalar, "1", "n, the number of states x1 ... xn"},
           {"initial", K::kVector, "0", "x(0): one value for every state, or n"},
           {"derivatives", K::kText, "-x1",
            "x1', x2', ...: one expression per state, separated by ';': x2; -x1 + u1"},
           {"outputs", K::kText, "", "y's elements, separated by ';'; empty: y = x"},
           {"inputs", K::kScalar, "0",
            std::string("0: none (the default); ") + kInputsRule +
                "; direct feedthrough only from an input an output names"}},
          {},  // none by default: the ports are the 'inputs' parameter's
          {{"y", "one element per output expression, or the state x"}},
          [](const ParameterValues& p) {
            return std::make_unique<ODE>(
                count_of(p.scalar("states"), "states", 1), p.vector("initial"),
                p.text("derivatives"), p.text("outputs"), count_of(p.scalar("inputs"), "inputs", 0),
                scope_constants(p));
          }};
}

}  // namespace

void register_expression_blocks(BlockRegistry& registry) {
  registry.add(fcn_type());
  registry.add(ode_type());
}

}  // namespace blockflow::blocks
