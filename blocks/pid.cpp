#include "pid.h"

#include "blockflow/error.h"
#include "choice.h"

namespace blockflow::blocks {

PIDForm pid_form(const std::string& text) {
  return choice_of<PIDForm>("form", text, {"parallel", "ideal"});
}

AntiWindup anti_windup(const std::string& text) {
  return choice_of<AntiWindup>("antiwindup", text, {"none", "clamping", "backcalculation"});
}

// --- PIDLaw ------------------------------------------------------------------------------

PIDLaw::PIDLaw(PIDGains gains, Limits limits, Eigen::VectorXd initial)
    : g_(gains), limits_(std::move(limits)), initial_(std::move(initial)) {
  if (!(g_.N > 0)) throw BlockError("N must be positive: the derivative filter is N/(s+N)");
  if (g_.antiwindup != AntiWindup::kNone && !limits_.any()) {
    throw BlockError(std::string("antiwindup=\"") +
                     (g_.antiwindup == AntiWindup::kClamping ? "clamping" : "backcalculation") +
                     "\" needs an output limit: give lower or upper");
  }
}

double PIDLaw::integrator_input(double e, double u, double y, int side) const {
  if (clamped(e, side)) return 0;
  const double in = push(e);
  return g_.antiwindup == AntiWindup::kBackCalculation ? in + g_.Kb * (y - u) : in;
}

// --- PID ---------------------------------------------------------------------------------
//
// Continuous state: the integrator's output per element, then (with D) the filter's state
// f per element, f' = N (e - f), d = N (e - f). Modes (with limits): the limit y is at per
// element, then whether clamping stops the integrator.

PID::PID(PIDLaw law) : law_(std::move(law)) {
  const PIDGains& g = law_.gains();
  // Else u is the integrator's state alone; but clamping reads e in output() (where it
  // chooses the mode), which must then be this instant's.
  const bool direct = g.P != 0 || g.D != 0 || g.antiwindup == AntiWindup::kClamping;
  declare_input("e", kInheritedWidth, direct ? Feedthrough::kDirect : Feedthrough::kNone);
  declare_output("u");
  declare_sample_time(SampleTime::continuous());
}

void PID::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  out[0] = law_.initial().width_or(in[0]);
}

void PID::configure(Configuration& config) {
  const int n = law_.initial().check(config);
  law_.limits().check(n, "input 'e'");
  config.set_continuous_state_size(n * (law_.has_filter() ? 2 : 1));
  if (law_.limits().any()) {
    config.set_mode_count(2 * n);
    const bool clamping = law_.gains().antiwindup == AntiWindup::kClamping;
    config.set_zero_crossing_count((clamping ? 3 : 2) * n);
  }
}

void PID::initialize(InitialContext& c) const {
  auto x = c.continuous_state();
  const int n = c.input_width(0);
  law_.initial().fill(Context::Vector(x.data(), n));
  x.tail(x.size() - n).setZero();  // the filter starts at 0, as Simulink's
}

PID::Point PID::at(const Context& c, int i) const {
  const auto x = c.continuous_state();
  const int n = c.input_width(0);
  Point p{};
  p.e = c.input(0)[i];
  p.d = law_.has_filter() ? law_.gains().N * (p.e - x[n + i]) : 0;
  p.u = law_.unlimited(p.e, x[i], p.d);
  p.y = p.u;
  const Limits& limits = law_.limits();
  if (!limits.any()) return p;
  if (c.hold_mode()) {  // the modes of the last major step, until the crossing is found
    const auto mode = c.modes();
    p.side = static_cast<int>(mode[i]);
    p.clamped = mode[n + i] != 0;
  } else {
    p.side = limits.side(p.u, i);
    p.clamped = law_.clamped(p.e, p.side);
  }
  if (p.side != 0) p.y = p.side < 0 ? limits.lower(i) : limits.upper(i);
  return p;
}

void PID::output(Context& c) const {
  auto y = c.output(0);
  const int n = c.input_width(0);
  const bool record = law_.limits().any() && c.major_step() && !c.hold_mode();
  for (int i = 0; i < n; ++i) {
    const Point p = at(c, i);
    y[i] = p.y;
    if (record) {
      c.modes()[i] = p.side;
      c.modes()[n + i] = p.clamped ? 1 : 0;
    }
  }
}

void PID::derivatives(Context& c) const {
  auto dx = c.derivatives();
  const int n = c.input_width(0);
  const PIDGains& g = law_.gains();
  for (int i = 0; i < n; ++i) {
    const Point p = at(c, i);
    double in = p.clamped ? 0 : law_.push(p.e);
    if (g.antiwindup == AntiWindup::kBackCalculation) in += g.Kb * (p.y - p.u);
    dx[i] = in;
    if (law_.has_filter()) dx[n + i] = p.d;
  }
}

void PID::zero_crossings(Context& c, std::span<double> g) const {
  const auto x = c.continuous_state();
  const auto e = c.input(0);
  const int n = c.input_width(0);
  const Limits& limits = law_.limits();
  const bool clamping = law_.gains().antiwindup == AntiWindup::kClamping;
  const int per = clamping ? 3 : 2;
  for (int i = 0; i < n; ++i) {
    const double d = law_.has_filter() ? law_.gains().N * (e[i] - x[n + i]) : 0;
    const double u = law_.unlimited(e[i], x[i], d);
    // A missing limit: a function that never changes sign.
    g[per * i] = limits.has_lower() ? u - limits.lower(i) : 1;
    g[per * i + 1] = limits.has_upper() ? u - limits.upper(i) : 1;
    if (clamping) g[per * i + 2] = law_.push(e[i]);  // where the clamp lets go, or takes hold
  }
}

// --- DiscretePID -------------------------------------------------------------------------
//
// Discrete state: the integrator's state x_i per element, then (with D) the filter's x_f.
// With share s (0 forward, 1 backward, 1/2 trapezoidal) of the current input in each
// integrator's output:
//   d(k) = N (e(k) - x_f(k)) / (1 + s N T),   x_f(k+1) = x_f(k) + T d(k)
//   i(k) = x_i(k) + s T push(e(k)),           x_i(k+1) = x_i(k) + T w(k)
// with w(k) the integrator's input (PIDLaw::integrator_input) from u(k) and y(k): the
// anti-windup of step k acts from step k+1 on, so there is no algebraic loop (Simulink's
// exactly, for forward Euler).

DiscretePID::DiscretePID(PIDLaw law, SampleTime sample_time, IntegrationMethod method)
    : law_(std::move(law)), T_(sample_time.period()), share_(current_share(method)) {
  const PIDGains& g = law_.gains();
  const bool direct = g.P != 0 || g.D != 0 || (share_ != 0 && g.I != 0);
  declare_input("e", kInheritedWidth, direct ? Feedthrough::kDirect : Feedthrough::kNone);
  declare_output("u");
  declare_sample_time(sample_time);
}

void DiscretePID::infer_output_widths(std::span<const int> in, std::span<int> out) const {
  out[0] = law_.initial().width_or(in[0]);
}

void DiscretePID::configure(Configuration& config) {
  const int n = law_.initial().check(config);
  law_.limits().check(n, "input 'e'");
  config.set_discrete_state_size(n * (law_.has_filter() ? 2 : 1));
}

void DiscretePID::initialize(InitialContext& c) const {
  auto x = c.discrete_state();
  const int n = c.input_width(0);
  law_.initial().fill(Context::Vector(x.data(), n));
  x.tail(x.size() - n).setZero();
}

DiscretePID::Point DiscretePID::at(const Context& c, int i) const {
  const auto x = c.discrete_state();
  const int n = c.input_width(0);
  const PIDGains& g = law_.gains();
  Point p{};
  p.e = c.input(0)[i];
  p.d = law_.has_filter() ? g.N * (p.e - x[n + i]) / (1 + share_ * g.N * T_) : 0;
  p.u = law_.unlimited(p.e, x[i] + share_ * T_ * law_.push(p.e), p.d);
  p.side = law_.limits().side(p.u, i);
  p.y = law_.limits().clamp(p.u, i);
  return p;
}

void DiscretePID::output(Context& c) const {
  auto y = c.output(0);
  for (int i = 0; i < y.size(); ++i) y[i] = at(c, i).y;
}

void DiscretePID::update(Context& c) const {
  auto x = c.discrete_state();
  const int n = c.input_width(0);
  for (int i = 0; i < n; ++i) {
    const Point p = at(c, i);
    x[i] += T_ * law_.integrator_input(p.e, p.u, p.y, p.side);
    if (law_.has_filter()) x[n + i] += T_ * p.d;
  }
}

// --- Registration ------------------------------------------------------------------------

namespace {

std::vector<ParameterSpec> pid_parameters() {
  using K = ParameterKind;
  return {{"P", K::kScalar, "1", "proportional gain"},
          {"I", K::kScalar, "1", "integral gain [1/s]"},
          {"D", K::kScalar, "0", "derivative gain [s]"},
          {"N", K::kScalar, "100", "derivative filter coefficient [1/s]: D N s/(s+N)"},
          {"form", K::kText, "parallel",
           "parallel: P + I/s + D N s/(s+N); ideal: P (1 + I/s + D N s/(s+N)), P applied "
           "before the branches (Simulink's), so that initial and Kb act on u as in parallel"},
          {"lower", K::kVector, "", "lower limit of the output (empty: none)"},
          {"upper", K::kVector, "", "upper limit of the output (empty: none)"},
          {"antiwindup", K::kText, "none",
           "none, clamping (the integrator stops while the output is limited and its input "
           "pushes further out) or backcalculation (its input gains Kb (y - u)); needs a limit"},
          {"Kb", K::kScalar, "1", "back-calculation gain [1/s]"},
          {"initial", K::kVector, "0",
           "the integrator's output at the start, in u's units in both forms, one value or one "
           "per element (the derivative filter starts at 0)"}};
}

PIDLaw pid_law(const ParameterValues& p) {
  PIDGains g;
  g.P = p.scalar("P");
  g.I = p.scalar("I");
  g.D = p.scalar("D");
  g.N = p.scalar("N");
  g.form = pid_form(p.text("form"));
  g.antiwindup = anti_windup(p.text("antiwindup"));
  g.Kb = p.scalar("Kb");
  return PIDLaw(g, Limits(p.vector("lower"), p.vector("upper")), p.vector("initial"));
}

}  // namespace

void register_pid_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  registry.add({"PID",
                "continuous PID controller with a filtered derivative, output limits and "
                "anti-windup (Simulink's PID Controller)",
                pid_parameters(),
                {{"e", "the error, any width (no direct feedthrough when P = D = 0)"}},
                {{"u", "the control, limited to [lower, upper]"}},
                [](const ParameterValues& p) { return std::make_unique<PID>(pid_law(p)); },
                "with lower or upper: u - lower and u - upper per element, and with "
                "antiwindup=\"clamping\" the integrator's input I e (where the clamp "
                "switches)"});
  std::vector<ParameterSpec> discrete = pid_parameters();
  discrete.push_back({"method", K::kText, "forward",
                      "forward, backward or trapezoidal: how the integrator and the filter "
                      "approximate 1/s (forward Euler as Simulink's default)"});
  discrete.push_back({"sample_time", K::kVector, std::nullopt, "period [s], or PERIOD, OFFSET"});
  registry.add(
      {"DiscretePID",
       "discrete PID controller with a filtered derivative, output limits and anti-windup "
       "(Simulink's Discrete PID Controller; with backward or trapezoidal, the anti-windup "
       "of a step acts from the next one)",
       std::move(discrete),
       {{"e", "the error, any width"}},
       {{"u", "the control, limited to [lower, upper]"}},
       [](const ParameterValues& p) {
         return std::make_unique<DiscretePID>(pid_law(p),
                                              SampleTime::periodic(p.vector("sample_time")),
                                              integration_method(p.text("method"), "method"));
       }});
}

}  // namespace blockflow::blocks
