#include "arithmetic.h"

#include <algorithm>
#include <cmath>
#include "elementwise.h"

#include "blockflow/error.h"

namespace blockflow::blocks {
namespace {

std::string width_text(int w) {
  return std::to_string(w);
}

}  // namespace

// --- Gain ------------------------------------------------------------------------------

Gain::Gain(Eigen::MatrixXd gain, bool matrix)
    : scalar_(gain.size() == 1 ? gain(0, 0) : 0), matrix_(matrix) {
  // An empty gain would make an output of width 0, which nothing downstream can take.
  if (gain.size() == 0) throw BlockError("gain is empty; give a number, a vector or a matrix");
  if (matrix_ || gain.size() != 1) gain_ = std::make_unique<const Eigen::MatrixXd>(std::move(gain));
  declare_input("u");
  declare_output("y", matrix_ ? static_cast<int>(gain_->rows()) : kInheritedWidth);
  declare_sample_time(SampleTime::inherited());
}

void Gain::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  if (matrix_) return;  // declared: the rows of K
  out[0] = gain_ ? static_cast<int>(gain_->size()) : in[0];
}

void Gain::configure(Configuration& config) {
  const int u = config.input_width(0);
  if (matrix_ && u != gain_->cols()) {
    throw BlockError("input 'u' has width " + width_text(u) + ", but the gain matrix has " +
                     width_text(static_cast<int>(gain_->cols())) + " columns");
  }
  if (!matrix_ && gain_ && u != 1 && u != gain_->size()) {
    throw BlockError("input 'u' has width " + width_text(u) + ", but the gain has " +
                     width_text(static_cast<int>(gain_->size())) + " elements");
  }
  scalar_io_ = !gain_ && u == 1;
  config.set_supplies_jacobian();
}

bool Gain::jacobian(const Context& c, BlockJacobian& jacobian) const {
  const int u = c.input_width(0), y = c.output_width(0);
  for (int i = 0; i < y; ++i) {
    if (matrix_) {
      for (int k = 0; k < u; ++k) {
        if ((*gain_)(i, k) != 0) jacobian.output_by_input(0, i, 0, k, (*gain_)(i, k));
      }
    } else {
      jacobian.output_by_input(0, i, 0, u == 1 ? 0 : i, gain_ ? (*gain_)(i, 0) : scalar_);
    }
  }
  return true;
}

// Out of line, so that the scalar path in output() needs no stack frame.
[[gnu::noinline]] void Gain::general_output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  if (matrix_) {
    y.noalias() = *gain_ * u;
  } else if (!gain_) {
    if (y.size() == 1) {
      y[0] = scalar_ * u[0];
    } else {
      y = scalar_ * u;
    }
  } else {
    for (int i = 0; i < y.size(); ++i) y[i] = (*gain_)(i, 0) * at(u, i);
  }
}

// --- Sum -------------------------------------------------------------------------------

Sum::Sum(const std::string& signs) {
  for (char s : signs) {
    if (s == ' ' || s == '|') continue;
    if (s != '+' && s != '-') {
      throw BlockError("signs must be a string of '+' and '-', like \"+-\" (got \"" + signs +
                       "\")");
    }
    signs_.push_back(s == '+' ? 1.0 : -1.0);
  }
  if (signs_.empty()) throw BlockError("signs is empty; write one '+' or '-' per input");
  for (std::size_t i = 0; i < signs_.size() && i < first_signs_.size(); ++i) {
    first_signs_[i] = static_cast<std::int8_t>(signs_[i]);
  }
  for (std::size_t i = 0; i < signs_.size(); ++i) declare_input(std::to_string(i + 1));
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Sum::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  if (signs_.size() == 1) {
    out[0] = 1;
    return;
  }
  Block::infer_output_widths(in, out);
}

void Sum::configure(Configuration& config) {
  if (signs_.size() > 1) Block::configure(config);
  bool scalars = signs_.size() == 2 && config.output_width(0) == 1;
  for (int p = 0; p < config.input_count(); ++p) scalars &= config.input_width(p) == 1;
  scalar_inputs_ = scalars ? 2 : 0;
  config.set_supplies_jacobian();
}

bool Sum::jacobian(const Context& c, BlockJacobian& jacobian) const {
  if (signs_.size() == 1) {  // the sum of u's elements
    for (int k = 0; k < c.input_width(0); ++k) jacobian.output_by_input(0, 0, 0, k, signs_[0]);
    return true;
  }
  for (int i = 0; i < c.output_width(0); ++i) {
    for (std::size_t p = 0; p < signs_.size(); ++p) {
      const int port = static_cast<int>(p);
      jacobian.output_by_input(0, i, port, c.input_width(port) == 1 ? 0 : i, signs_[p]);
    }
  }
  return true;
}

[[gnu::noinline]] void Sum::general_output(Context& c) const {
  auto y = c.output(0);
  if (signs_.size() == 1) {
    y[0] = signs_[0] * c.input(0).sum();
    return;
  }
  if (y.size() == 1) {  // the common scalar case, without the loop over elements
    const std::size_t n = signs_.size();
    double v = 0;
    for (std::size_t p = 0; p < n; ++p) {
      v += (p < first_signs_.size() ? first_signs_[p] : signs_[p]) *
           c.input_value(static_cast<int>(p));
    }
    y[0] = v;
    return;
  }
  y.setZero();
  for (std::size_t p = 0; p < signs_.size(); ++p) {
    const auto u = c.input(static_cast<int>(p));
    if (u.size() == 1) {
      y.array() += signs_[p] * u[0];
    } else {
      y += signs_[p] * u;
    }
  }
}

// --- Product ---------------------------------------------------------------------------

Product::Product(const std::string& ops) {
  for (char o : ops) {
    if (o == ' ') continue;
    if (o != '*' && o != '/') {
      throw BlockError("ops must be a string of '*' and '/', like \"**/\" (got \"" + ops + "\")");
    }
    divide_.push_back(o == '/');
  }
  if (divide_.empty()) throw BlockError("ops is empty; write one '*' or '/' per input");
  for (std::size_t i = 0; i < divide_.size(); ++i) declare_input(std::to_string(i + 1));
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Product::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  if (divide_.size() == 1) {
    out[0] = 1;
    return;
  }
  Block::infer_output_widths(in, out);
}

void Product::configure(Configuration& config) {
  if (divide_.size() > 1) Block::configure(config);
  config.set_supplies_jacobian();
}

// Each factor's partial: the product of the others, times its own derivative (1, or -1/u^2
// for a divisor); taken factor by factor, so that a zero factor needs no division.
bool Product::jacobian(const Context& c, BlockJacobian& jacobian) const {
  if (divide_.size() == 1) {
    const auto u = c.input(0);
    for (Eigen::Index k = 0; k < u.size(); ++k) {
      double others = 1;
      for (Eigen::Index l = 0; l < u.size(); ++l) others *= l == k ? 1.0 : u[l];
      const double p = others * u[k];
      const int element = static_cast<int>(k);
      jacobian.output_by_input(0, 0, 0, element, divide_[0] ? -others / (p * p) : others);
    }
    return true;
  }
  for (int i = 0; i < c.output_width(0); ++i) {
    for (std::size_t p = 0; p < divide_.size(); ++p) {
      double others = 1;
      for (std::size_t q = 0; q < divide_.size(); ++q) {
        if (q == p) continue;
        const double v = at(c.input(static_cast<int>(q)), i);
        others = divide_[q] ? others / v : others * v;
      }
      const auto u = c.input(static_cast<int>(p));
      const double own = divide_[p] ? -1 / (at(u, i) * at(u, i)) : 1.0;
      jacobian.output_by_input(0, i, static_cast<int>(p), u.size() == 1 ? 0 : i, others * own);
    }
  }
  return true;
}

void Product::output(Context& c) const {
  auto y = c.output(0);
  if (divide_.size() == 1) {
    const double p = c.input(0).prod();
    y[0] = divide_[0] ? 1.0 / p : p;
    return;
  }
  y.setOnes();
  for (std::size_t p = 0; p < divide_.size(); ++p) {
    const auto u = c.input(static_cast<int>(p));
    for (int i = 0; i < y.size(); ++i) {
      if (divide_[p]) {
        y[i] /= at(u, i);
      } else {
        y[i] *= at(u, i);
      }
    }
  }
}

// --- Saturation ------------------------------------------------------------------------

Saturation::Saturation(Eigen::VectorXd lower, Eigen::VectorXd upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  // Lengths before any element is read: the loop below indexes both limits.
  if (lower_.size() == 0) throw BlockError("lower is empty; give one limit, or one per element");
  if (upper_.size() == 0) throw BlockError("upper is empty; give one limit, or one per element");
  const Eigen::Index n = std::max(lower_.size(), upper_.size());
  if ((lower_.size() != 1 && lower_.size() != n) || (upper_.size() != 1 && upper_.size() != n)) {
    throw BlockError("lower and upper have different lengths (" + std::to_string(lower_.size()) +
                     " and " + std::to_string(upper_.size()) + "); use one length, or scalars");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (lower_[lower_.size() == 1 ? 0 : i] > upper_[upper_.size() == 1 ? 0 : i]) {
      throw BlockError("lower is above upper");
    }
  }
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void Saturation::configure(Configuration& config) {
  const int u = config.input_width(0);
  config.set_mode_count(u);               // per element: -1 at lower, 0 between, +1 at upper
  config.set_zero_crossing_count(2 * u);  // u - lower and u - upper
  for (const Eigen::VectorXd* limit : {&lower_, &upper_}) {
    if (limit->size() != 1 && limit->size() != u) {
      throw BlockError("input 'u' has width " + width_text(u) + ", but the limits have " +
                       width_text(static_cast<int>(limit->size())) + " elements");
    }
  }
}

void Saturation::output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < y.size(); ++i) {
    const double lo = lower_[lower_.size() == 1 ? 0 : i];
    const double hi = upper_[upper_.size() == 1 ? 0 : i];
    if (c.hold_mode()) {  // the mode of the last major step, until the crossing is found
      y[i] = mode[i] < 0 ? lo : mode[i] > 0 ? hi : u[i];
      continue;
    }
    y[i] = std::clamp(u[i], lo, hi);
    if (c.major_step()) mode[i] = u[i] < lo ? -1 : u[i] > hi ? 1 : 0;
  }
}

void Saturation::zero_crossings(Context& c, std::span<double> g) const {
  const auto u = c.input(0);
  for (int i = 0; i < u.size(); ++i) {
    g[2 * i] = u[i] - lower_[lower_.size() == 1 ? 0 : i];
    g[2 * i + 1] = u[i] - upper_[upper_.size() == 1 ? 0 : i];
  }
}

// --- Abs and Sign ----------------------------------------------------------------------

AbsOrSign::AbsOrSign(bool sign) : sign_(sign) {
  declare_input("u");
  declare_output("y");
  declare_sample_time(SampleTime::inherited());
}

void AbsOrSign::configure(Configuration& config) {
  config.set_mode_count(config.input_width(0));           // sign(u) per element
  config.set_zero_crossing_count(config.input_width(0));  // at u = 0
}

void AbsOrSign::output(Context& c) const {
  const auto u = c.input(0);
  auto y = c.output(0);
  auto mode = c.modes();
  for (int i = 0; i < u.size(); ++i) {
    double s = u[i] > 0 ? 1 : u[i] < 0 ? -1 : 0;
    if (c.hold_mode() && mode[i] != 0) {  // from exactly 0 the sign is whatever u takes
      s = mode[i];
    } else if (c.major_step()) {
      mode[i] = s;
    }
    // |u| itself unless the mode is held: s * u would make |-0| a negative zero.
    y[i] = sign_ ? s : c.hold_mode() && mode[i] != 0 ? s * u[i] : std::abs(u[i]);
  }
}

void AbsOrSign::zero_crossings(Context& c, std::span<double> g) const {
  const auto u = c.input(0);
  for (int i = 0; i < u.size(); ++i) g[i] = u[i];
}

void register_arithmetic_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add(
      {"Gain",
       "y = k .* u, or y = K * u when the gain is written with rows",
       {{"gain", K::kMatrix, "1", "scalar, vector (element-wise) or matrix with ';' between rows"}},
       {{"u", "any width"}},
       {{"y", "k .* u, or K * u"}},
       [](const ParameterValues& p) {
         return std::make_unique<Gain>(p.matrix("gain"), p.has_rows("gain"));
       }});
  registry.add({"Sum",
                "adds and subtracts its inputs",
                {{"signs", K::kText, "++", "one '+' or '-' per input, e.g. \"+-\""}},
                {{"1, 2, ...", "one per sign; equal widths, or scalars"}},
                {{"y", "the signed sum (one sign: the sum of the input's elements)"}},
                [](const ParameterValues& p) { return std::make_unique<Sum>(p.text("signs")); }});
  registry.add({"Product",
                "multiplies and divides its inputs element-wise",
                {{"ops", K::kText, "**", "one '*' or '/' per input, e.g. \"**/\""}},
                {{"1, 2, ...", "one per op; equal widths, or scalars"}},
                {{"y", "the product (one op: the product of the input's elements)"}},
                [](const ParameterValues& p) { return std::make_unique<Product>(p.text("ops")); }});
  registry.add(
      {"Saturation",
       "limits its input to [lower, upper]",
       {{"lower", K::kVector, "-1", "lower limit"}, {"upper", K::kVector, "1", "upper limit"}},
       {{"u", "any width"}},
       {{"y", "the limited input"}},
       [](const ParameterValues& p) {
         return std::make_unique<Saturation>(p.vector("lower"), p.vector("upper"));
       },
       "u - lower and u - upper, per element"});
  registry.add({"Abs",
                "the absolute value |u|, element-wise",
                {},
                {{"u", "any width"}},
                {{"y", "|u|"}},
                [](const ParameterValues&) { return std::make_unique<AbsOrSign>(false); },
                "u, per element (the kink at 0)"});
  registry.add({"Sign",
                "the sign of u, element-wise: -1, 0 (at u = 0) or 1",
                {},
                {{"u", "any width"}},
                {{"y", "sign(u)"}},
                [](const ParameterValues&) { return std::make_unique<AbsOrSign>(true); },
                "u, per element (the jumps at 0)"});
}

}  // namespace blockflow::blocks
