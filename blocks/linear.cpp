#include "linear.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <vector>

#include "blockflow/error.h"
#include "blockflow/expression.h"
#include "sample_time_parameter.h"

namespace blockflow::blocks {
namespace {

std::string size_text(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

// out += M v, column by column: no allocation, and no call overhead for the small sizes these
// blocks have.
void multiply_add(const Eigen::MatrixXd& m, const double* v, double* out) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    const double* column = m.data() + j * m.rows();
    for (Eigen::Index i = 0; i < m.rows(); ++i) out[i] += column[i] * v[j];
  }
}

// A matrix parameter as MATLAB reads it: a list written without ';' is a row.
Eigen::MatrixXd written_matrix(const ParameterValues& p, const char* name) {
  const Eigen::MatrixXd& m = p.matrix(name);
  return p.has_rows(name) ? m : Eigen::MatrixXd(m.transpose());
}

}  // namespace

// --- The model every block but the FIR runs --------------------------------------------

void LinearModel::output(const double* x, const double* u, double* y) const {
  // Without feedthrough u is not read: it may not be this instant's (nor finite).
  if (companion) {
    double v = d != 0 ? d * u[0] : 0.0;
    for (Eigen::Index i = 0; i < c.size(); ++i) v += c[i] * x[i];
    y[0] = v;
    return;
  }
  std::fill(y, y + outputs(), 0.0);
  multiply_add(C, x, y);
  if (direct) multiply_add(D, u, y);
}

void LinearModel::advance(const double* x, const double* u, double* next) const {
  if (companion) {  // next[0] = u - a.x; next[i] = x[i-1]
    const Eigen::Index n = a.size();
    if (n == 0) return;
    double v = u[0];
    for (Eigen::Index i = 0; i < n; ++i) v -= a[i] * x[i];
    for (Eigen::Index i = n - 1; i > 0; --i) next[i] = x[i - 1];
    next[0] = v;
    return;
  }
  std::fill(next, next + states(), 0.0);
  multiply_add(A, x, next);
  multiply_add(B, u, next);
}

// H = (b0 s^n + ... + bn) / (s^n + a1 s^(n-1) + ... + an) after normalisation:
//   A = [-a1 ... -an; I 0], B = e1, C = [b1 - a1 b0, ..., bn - an b0], D = b0.
LinearModel transfer_function_model(Eigen::VectorXd numerator, const Eigen::VectorXd& denominator) {
  if (denominator.size() == 0) {
    throw BlockError("denominator is empty; give its coefficients in descending powers");
  }
  if (denominator[0] == 0) {
    throw BlockError(
        "denominator's leading coefficient is 0; write it from its first nonzero "
        "coefficient");
  }
  if (numerator.size() == 0) {
    throw BlockError("numerator is empty; give its coefficients in descending powers");
  }
  Eigen::Index lead = 0;  // leading zeros of the numerator lower its degree
  while (lead + 1 < numerator.size() && numerator[lead] == 0) ++lead;
  numerator = numerator.tail(numerator.size() - lead).eval();
  const Eigen::Index n = denominator.size() - 1;
  if (numerator.size() - 1 > n) {
    throw BlockError("the transfer function is improper: the numerator has degree " +
                     std::to_string(numerator.size() - 1) + ", the denominator " +
                     std::to_string(n) +
                     "; the numerator's degree may be at most the "
                     "denominator's");
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);  // b0..bn, normalised
  b.tail(numerator.size()) = numerator / denominator[0];

  LinearModel m;
  m.companion = true;
  m.a = denominator.tail(n) / denominator[0];
  m.d = b[0];
  m.c = b.tail(n) - m.a * m.d;
  m.A = Eigen::MatrixXd::Zero(n, n);
  if (n > 0) {
    m.A.row(0) = -m.a.transpose();
    m.A.bottomLeftCorner(n - 1, n - 1).setIdentity();
  }
  m.B = Eigen::MatrixXd::Zero(n, 1);
  if (n > 0) m.B(0, 0) = 1;
  m.C = m.c.transpose();
  m.D = Eigen::MatrixXd::Constant(1, 1, m.d);
  m.initial = Eigen::VectorXd::Zero(n);
  m.direct = m.feedthrough();
  return m;
}

LinearModel state_space_model(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                              Eigen::MatrixXd D, const Eigen::VectorXd& initial) {
  if (A.size() == 0) throw BlockError("A is empty; give an n x n matrix, rows separated by ';'");
  if (A.rows() != A.cols()) {
    throw BlockError("A is " + size_text(A) + "; it must be square (n x n)");
  }
  const std::string n = std::to_string(A.rows()), a_is = ", but A is " + size_text(A);
  if (B.size() == 0) throw BlockError("B is empty; give an n x m matrix");
  if (B.rows() != A.rows()) {
    throw BlockError("B is " + size_text(B) + a_is + ": B must have " + n +
                     " rows (n x m; rows are separated by ';')");
  }
  if (C.size() == 0) throw BlockError("C is empty; give a p x n matrix");
  if (C.cols() != A.rows()) {
    throw BlockError("C is " + size_text(C) + a_is + ": C must have " + n + " columns (p x n)");
  }
  if (D.size() == 1 && D(0, 0) == 0) D = Eigen::MatrixXd::Zero(C.rows(), B.cols());
  if (D.rows() != C.rows() || D.cols() != B.cols()) {
    throw BlockError("D is " + size_text(D) + ", but it must be " + std::to_string(C.rows()) + "x" +
                     std::to_string(B.cols()) + " (p x m: C's rows by B's columns), or 0");
  }
  LinearModel m;
  if (initial.size() == 1) {
    m.initial = Eigen::VectorXd::Constant(A.rows(), initial[0]);
  } else if (initial.size() == A.rows()) {
    m.initial = initial;
  } else {
    throw BlockError("initial has " + std::to_string(initial.size()) + " elements" + a_is +
                     ": give one value, or " + n);
  }
  m.A = std::move(A);
  m.B = std::move(B);
  m.C = std::move(C);
  m.D = std::move(D);
  m.direct = m.feedthrough();
  return m;
}

// --- Roots ------------------------------------------------------------------------------

namespace {

struct Root {
  double re = 0, im = 0;
  std::string written;
};

// One term of a root: [sign] number [i|j], or [sign] i|j. Advances `at`; false if none.
bool read_term(const std::string& s, std::size_t& at, double& value, bool& imaginary) {
  double sign = 1;
  if (at < s.size() && (s[at] == '+' || s[at] == '-')) sign = s[at++] == '-' ? -1 : 1;
  imaginary = false;
  if (at < s.size() && (s[at] == 'i' || s[at] == 'j')) {
    value = sign;
    imaginary = true;
    ++at;
    return true;
  }
  if (at >= s.size() || !(std::isdigit(static_cast<unsigned char>(s[at])) || s[at] == '.')) {
    return false;
  }
  char* end = nullptr;
  value = sign * std::strtod(s.c_str() + at, &end);
  at = static_cast<std::size_t>(end - s.c_str());
  if (at < s.size() && (s[at] == 'i' || s[at] == 'j')) {
    imaginary = true;
    ++at;
  }
  return std::isfinite(value);
}

// "a", "bi", "a+bi", "a-bi" (j for i), or nothing.
std::optional<Root> read_root(const std::string& text) {
  Root r{0, 0, text};
  std::size_t at = 0;
  double v = 0;
  bool imaginary = false;
  if (!read_term(text, at, v, imaginary)) return std::nullopt;
  (imaginary ? r.im : r.re) = v;
  if (at < text.size() && !imaginary && (text[at] == '+' || text[at] == '-')) {
    if (!read_term(text, at, v, imaginary) || !imaginary) return std::nullopt;
    r.im = v;
  }
  if (at != text.size()) return std::nullopt;
  return r;
}

// p(x) *= (x^2 + q1 x + q2), or (x + q1) when `quadratic` is false.
void multiply(std::vector<double>& p, double q1, double q2, bool quadratic) {
  p.resize(p.size() + (quadratic ? 2 : 1), 0.0);
  for (std::size_t k = p.size() - 1; k > 0; --k) {
    p[k] += q1 * p[k - 1];
    if (quadratic && k > 1) p[k] += q2 * p[k - 2];
  }
}

}  // namespace

Eigen::VectorXd polynomial_from_roots(const std::string& written, const std::string& parameter,
                                      const ExpressionScope* scope) {
  // MATLAB's brackets may be kept: "[-1+2i -1-2i]", "[]"; a column's ';' separates too.
  std::string roots = written;
  const std::size_t first = roots.find_first_not_of(" \t\r\n");
  const std::size_t last = roots.find_last_not_of(" \t\r\n");
  if (first != std::string::npos && roots[first] == '[' && roots[last] == ']') {
    roots = roots.substr(first + 1, last - first - 1);
  }
  std::vector<Root> read;
  std::string token;
  for (std::size_t i = 0; i <= roots.size(); ++i) {
    const char ch = i < roots.size() ? roots[i] : ' ';
    if (ch != ',' && ch != ';' && !std::isspace(static_cast<unsigned char>(ch))) {
      token += ch;
      continue;
    }
    if (token.empty()) continue;
    std::optional<Root> r = read_root(token);
    // A real root written with parameters starts with a name: "-wn", "-a/2".
    const std::size_t name = token.find_first_not_of("+-");
    if (!r && scope != nullptr && name < token.size() &&
        (std::isalpha(static_cast<unsigned char>(token[name])) || token[name] == '(')) {
      try {
        r = Root{scope->scalar(token), 0, token};
      } catch (const std::invalid_argument& e) {
        throw BlockError(parameter + ": " + e.what());
      }
    }
    if (!r) {
      throw BlockError(parameter + ": cannot read '" + token +
                       "' as a real number, a+bi or bi (write a+bi without spaces)");
    }
    read.push_back(*r);
    token.clear();
  }
  std::vector<double> p{1.0};
  std::vector<bool> paired(read.size(), false);
  for (std::size_t i = 0; i < read.size(); ++i) {
    const Root& r = read[i];
    if (r.im == 0) {
      multiply(p, -r.re, 0, false);
      continue;
    }
    if (paired[i]) continue;
    std::size_t j = i + 1;
    while (j < read.size() && (paired[j] || read[j].re != r.re || read[j].im != -r.im)) ++j;
    if (j == read.size()) {
      throw BlockError(parameter + ": '" + r.written + "' has no conjugate among the " + parameter +
                       "; complex " + parameter + " must come in conjugate pairs (a+bi with a-bi)");
    }
    paired[j] = true;
    multiply(p, -2 * r.re, r.re * r.re + r.im * r.im, true);
  }
  return Eigen::Map<const Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(p.size()));
}

// --- LinearSystem: TransferFunction, ZeroPoleGain, StateSpace ----------------------------

LinearSystem::LinearSystem(LinearModel model) : model_(std::move(model)) {
  declare_input("u", model_.inputs(),
                model_.feedthrough() ? Feedthrough::kDirect : Feedthrough::kNone);
  declare_output("y", model_.outputs());
  declare_sample_time(SampleTime::continuous());
}

void LinearSystem::configure(Configuration& config) {
  config.set_continuous_state_size(model_.states());
  config.set_supplies_jacobian();
}

void LinearSystem::initialize(InitialContext& c) const {
  c.continuous_state() = model_.initial;
}

void LinearSystem::output(Context& c) const {
  model_.output(c.continuous_state().data(), c.input(0).data(), c.output(0).data());
}

void LinearSystem::derivatives(Context& c) const {
  model_.advance(c.continuous_state().data(), c.input(0).data(), c.derivatives().data());
}

// Its own matrices: A, B of the derivatives, C, D of y (D only with direct feedthrough).
bool LinearSystem::jacobian(const Context&, BlockJacobian& jacobian) const {
  const LinearModel& m = model_;
  for (int i = 0; i < m.states(); ++i) {
    for (int j = 0; j < m.states(); ++j) {
      if (m.A(i, j) != 0) jacobian.derivative_by_state(i, j, m.A(i, j));
    }
    for (int k = 0; k < m.inputs(); ++k) {
      if (m.B(i, k) != 0) jacobian.derivative_by_input(i, 0, k, m.B(i, k));
    }
  }
  for (int r = 0; r < m.outputs(); ++r) {
    for (int j = 0; j < m.states(); ++j) {
      if (m.C(r, j) != 0) jacobian.output_by_state(0, r, j, m.C(r, j));
    }
    for (int k = 0; k < m.inputs() && m.direct; ++k) {
      if (m.D(r, k) != 0) jacobian.output_by_input(0, r, 0, k, m.D(r, k));
    }
  }
  return true;
}

namespace {

BlockType transfer_function_type() {
  using K = ParameterKind;
  return {"TransferFunction",
          "y = num(s)/den(s) u: a proper SISO transfer function from a zero state",
          {{"numerator", K::kVector, "1", "coefficients in descending powers of s"},
           {"denominator", K::kVector, "1, 1",
            "coefficients in descending powers of s; degree at least the numerator's"}},
          {{"u", "scalar (direct feedthrough only when both degrees are equal)"}},
          {{"y", "scalar"}},
          [](const ParameterValues& p) {
            return std::make_unique<LinearSystem>(
                transfer_function_model(p.vector("numerator"), p.vector("denominator")));
          }};
}

BlockType zero_pole_gain_type() {
  using K = ParameterKind;
  const char* roots =
      "real numbers or parameters (\"-wn\"), or a+bi and a-bi in pairs (j for i), written "
      "without spaces, commas or spaces between; MATLAB's brackets too: [-1+2i -1-2i]";
  return {"ZeroPoleGain",
          "y = k (s - z1)...(s - zm) / ((s - p1)...(s - pn)) u, as a TransferFunction",
          {{"zeros", K::kText, "", std::string("the zeros: ") + roots + "; empty: none"},
           {"poles", K::kText, "-1", std::string("the poles, at least as many: ") + roots},
           {"gain", K::kScalar, "1", "k"}},
          {{"u", "scalar (direct feedthrough only when there are as many zeros as poles)"}},
          {{"y", "scalar"}},
          [](const ParameterValues& p) {
            ExpressionScope scope;
            for (const auto& [name, value] : p.numbers_in_scope()) scope.define(name, value);
            const Eigen::VectorXd zeros = polynomial_from_roots(p.text("zeros"), "zeros", &scope),
                                  poles = polynomial_from_roots(p.text("poles"), "poles", &scope);
            if (zeros.size() > poles.size()) {
              throw BlockError(std::to_string(zeros.size() - 1) + " zeros but " +
                               std::to_string(poles.size() - 1) +
                               " poles: the transfer function is improper; give at most as "
                               "many zeros as poles");
            }
            return std::make_unique<LinearSystem>(
                transfer_function_model(p.scalar("gain") * zeros, poles));
          }};
}

BlockType state_space_type() {
  using K = ParameterKind;
  return {"StateSpace",
          "x' = Ax + Bu, y = Cx + Du (D = 0, the default, is a p x m zero matrix)",
          {{"A", K::kMatrix, "-1", "n x n, rows separated by ';'"},
           {"B", K::kMatrix, "1", "n x m (a column: '0; 1')"},
           {"C", K::kMatrix, "1", "p x n"},
           {"D", K::kMatrix, "0", "p x m; 0 stands for p x m zeros"},
           {"initial", K::kVector, "0", "x(0): one value for every state, or n"}},
          {{"u", "width m (direct feedthrough only when D has a nonzero entry)"}},
          {{"y", "width p"}},
          [](const ParameterValues& p) {
            return std::make_unique<LinearSystem>(state_space_model(
                written_matrix(p, "A"), written_matrix(p, "B"), written_matrix(p, "C"),
                written_matrix(p, "D"), p.vector("initial")));
          }};
}

}  // namespace

// --- DiscreteLinearSystem: DiscreteTransferFunction, DiscreteStateSpace ------------------

DiscreteLinearSystem::DiscreteLinearSystem(LinearModel model, SampleTime sample_time)
    : model_(std::move(model)) {
  declare_input("u", model_.inputs(),
                model_.feedthrough() ? Feedthrough::kDirect : Feedthrough::kNone);
  declare_output("y", model_.outputs());
  declare_sample_time(sample_time);
}

void DiscreteLinearSystem::configure(Configuration& config) {
  // The companion form shifts in place; a general A needs room for x(k+1) beside x(k).
  config.set_discrete_state_size(model_.states() * (model_.companion ? 1 : 2));
}

void DiscreteLinearSystem::initialize(InitialContext& c) const {
  c.discrete_state().head(model_.states()) = model_.initial;
}

void DiscreteLinearSystem::output(Context& c) const {
  model_.output(c.discrete_state().data(), c.input(0).data(), c.output(0).data());
}

void DiscreteLinearSystem::update(Context& c) const {
  double* x = c.discrete_state().data();
  const int n = model_.states();
  if (model_.companion) {
    model_.advance(x, c.input(0).data(), x);  // reads each x[i] before writing it
    return;
  }
  model_.advance(x, c.input(0).data(), x + n);
  std::copy(x + n, x + 2 * n, x);
}

// --- DiscreteFIR ------------------------------------------------------------------------

DiscreteFIR::DiscreteFIR(Eigen::VectorXd coefficients, SampleTime sample_time)
    : b_(std::move(coefficients)) {
  if (b_.size() == 0) throw BlockError("coefficients is empty; give b0, b1, ...");
  declare_input("u", kInheritedWidth, b_[0] != 0 ? Feedthrough::kDirect : Feedthrough::kNone);
  declare_output("y");
  declare_sample_time(sample_time);
}

void DiscreteFIR::configure(Configuration& config) {
  Block::configure(config);  // u as wide as y
  // u(k-1), ..., u(k-N+1), each as wide as u, newest first.
  config.set_discrete_state_size(static_cast<int>(b_.size() - 1) * config.input_width(0));
}

void DiscreteFIR::output(Context& c) const {
  const double* u = c.input(0).data();
  const double* past = c.discrete_state().data();
  double* y = c.output(0).data();
  const int w = c.input_width(0);
  for (int e = 0; e < w; ++e) {
    double v = b_[0] != 0 ? b_[0] * u[e] : 0.0;  // b0 = 0: no feedthrough, u not read
    for (Eigen::Index i = 1; i < b_.size(); ++i) v += b_[i] * past[(i - 1) * w + e];
    y[e] = v;
  }
}

void DiscreteFIR::update(Context& c) const {
  auto past = c.discrete_state();
  const int w = c.input_width(0);
  if (past.size() == 0) return;
  std::copy_backward(past.data(), past.data() + past.size() - w, past.data() + past.size());
  std::copy(c.input(0).data(), c.input(0).data() + w, past.data());
}

namespace {

BlockType discrete_transfer_function_type() {
  using K = ParameterKind;
  return {"DiscreteTransferFunction",
          "y = num(z)/den(z) u: a proper SISO discrete transfer function from a zero state",
          {{"numerator", K::kVector, "1", "coefficients in descending powers of z"},
           {"denominator", K::kVector, "1, -0.5",
            "coefficients in descending powers of z; degree at least the numerator's"},
           kSampleTimeOrInherited},
          {{"u", "scalar (direct feedthrough only when both degrees are equal)"}},
          {{"y", "scalar"}},
          [](const ParameterValues& p) {
            return std::make_unique<DiscreteLinearSystem>(
                transfer_function_model(p.vector("numerator"), p.vector("denominator")),
                SampleTime::periodic_or_inherited(p.vector("sample_time")));
          }};
}

BlockType discrete_state_space_type() {
  using K = ParameterKind;
  return {
      "DiscreteStateSpace",
      "x(k+1) = Ax(k) + Bu(k), y(k) = Cx(k) + Du(k) (D = 0, the default, is p x m zeros)",
      {{"A", K::kMatrix, "0.5", "n x n, rows separated by ';'"},
       {"B", K::kMatrix, "1", "n x m (a column: '0; 1')"},
       {"C", K::kMatrix, "1", "p x n"},
       {"D", K::kMatrix, "0", "p x m; 0 stands for p x m zeros"},
       {"initial", K::kVector, "0", "x(0): one value for every state, or n"},
       kSampleTimeOrInherited},
      {{"u", "width m (direct feedthrough only when D has a nonzero entry)"}},
      {{"y", "width p"}},
      [](const ParameterValues& p) {
        return std::make_unique<DiscreteLinearSystem>(
            state_space_model(written_matrix(p, "A"), written_matrix(p, "B"),
                              written_matrix(p, "C"), written_matrix(p, "D"), p.vector("initial")),
            SampleTime::periodic_or_inherited(p.vector("sample_time")));
      }};
}

BlockType discrete_fir_type() {
  using K = ParameterKind;
  return {"DiscreteFIR",
          "y(k) = b0 u(k) + b1 u(k-1) + ... on each element, from u = 0 before the start",
          {{"coefficients", K::kVector, "0.5, 0.5", "b0, b1, ..."}, kSampleTimeOrInherited},
          {{"u", "any width (direct feedthrough only when b0 is nonzero)"}},
          {{"y", "as wide as u"}},
          [](const ParameterValues& p) {
            return std::make_unique<DiscreteFIR>(
                p.vector("coefficients"),
                SampleTime::periodic_or_inherited(p.vector("sample_time")));
          }};
}

}  // namespace

void register_linear_blocks(BlockRegistry& registry) {
  registry.add(transfer_function_type());
  registry.add(zero_pole_gain_type());
  registry.add(state_space_type());
  registry.add(discrete_transfer_function_type());
  registry.add(discrete_state_space_type());
  registry.add(discrete_fir_type());
}

}  // namespace blockflow::blocks
