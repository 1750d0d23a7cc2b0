// PID controllers, as Simulink's PID Controller and Discrete PID Controller, element-wise on
// the error e:
//   parallel  u = P e + I ∫e + D d,      ideal  u = P (e + I ∫e + D d)
// where d is the derivative of e through the filter N/(s+N) (D N s/(s+N) in all), and the
// output y = u limited to [lower, upper] when limits are given, with anti-windup:
//   clamping         the integrator stops while y is limited and its input pushes u further
//                    out (the sign of its input times P's in the ideal form is the limit's)
//   backcalculation  the integrator's input gains Kb (y - u)
//   PID          continuous: the integrator and the filter are solver states; the limits'
//                switch and the clamp's are zero crossings, their modes held through a step
//   DiscretePID  at a sample_time; integrator and filter by forward Euler (default),
//                backward Euler or the trapezoidal rule
#pragma once

#include <string>

#include "blockflow/registry.h"
#include "discrete.h"
#include "state_initial.h"

namespace blockflow::blocks {

enum class PIDForm { kParallel, kIdeal };
enum class AntiWindup { kNone, kClamping, kBackCalculation };

struct PIDGains {
  double P = 1, I = 1, D = 0, N = 100;
  PIDForm form = PIDForm::kParallel;
  AntiWindup antiwindup = AntiWindup::kNone;
  double Kb = 1;
};

// From the spec sheet's texts: BlockError for an unknown one.
PIDForm pid_form(const std::string& text);
AntiWindup anti_windup(const std::string& text);

// What PID and DiscretePID share: their parameters and the controller's algebra.
class PIDLaw {
 public:
  // BlockError: N not positive, anti-windup without a limit.
  PIDLaw(PIDGains gains, Limits limits, Eigen::VectorXd initial);

  const PIDGains& gains() const { return g_; }
  const Limits& limits() const { return limits_; }
  const InitialState& initial() const { return initial_; }
  bool has_filter() const { return g_.D != 0; }
  // u from e, the integrator's output and the filtered derivative d. With P = 0 e is not
  // read: without feedthrough it may not be this instant's (nor finite). The integrator's
  // output is in u's units in both forms: the ideal form applies P before its three branches
  // (Simulink's), so its integrator integrates P I e, `initial` is u's, and
  // back-calculation's Kb (y - u) enters it as in the parallel form.
  double unlimited(double e, double integral, double d) const {
    if (g_.form == PIDForm::kIdeal) return (g_.P != 0 ? g_.P * (e + g_.D * d) : 0.0) + integral;
    return (g_.P != 0 ? g_.P * e : 0.0) + integral + g_.D * d;
  }
  // The integrator's input: push(e), stopped by clamping when `side` (the limit y is at: -1, 0,
  // +1) is where it pushes u, plus Kb (y - u) by back-calculation.
  double integrator_input(double e, double u, double y, int side) const;
  // True when clamping stops the integrator at limit `side` for error e.
  bool clamped(double e, int side) const {
    return g_.antiwindup == AntiWindup::kClamping && side * push(e) > 0;
  }
  // The integrator's push on u: I e, times P in the ideal form.
  double push(double e) const { return (g_.form == PIDForm::kIdeal ? g_.P : 1) * g_.I * e; }

 private:
  PIDGains g_;
  Limits limits_;
  InitialState initial_;
};

class PID final : public Block {
 public:
  // <block type="PID" name="c" P="2" I="1" D="0.1" N="100" lower="-1" upper="1"
  //        antiwindup="clamping"/>
  explicit PID(PIDLaw law);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  void output(Context& c) const override;
  void derivatives(Context& c) const override;
  void zero_crossings(Context& c, std::span<double> g) const override;

 private:
  struct Point {
    double e, u, y, d;
    int side;  // the limit y is at
    bool clamped;
  };
  // Element i at the context's time and state, with the modes held when the context says.
  Point at(const Context& c, int i) const;
  PIDLaw law_;
};

class DiscretePID final : public Block {
 public:
  // <block type="DiscretePID" name="c" P="2" I="1" sample_time="0.01" upper="1"
  //        antiwindup="backcalculation" Kb="0.5"/>
  DiscretePID(PIDLaw law, SampleTime sample_time, IntegrationMethod method);
  void infer_output_widths(std::span<const int> in, std::span<int> out) const override;
  void configure(Configuration& config) override;
  void initialize(InitialContext& c) const override;
  void output(Context& c) const override;
  void update(Context& c) const override;

 private:
  struct Point {
    double e, u, y, d;
    int side;
  };
  Point at(const Context& c, int i) const;
  PIDLaw law_;
  double T_;
  double share_;  // of T times the current input in the integrator's and filter's output
};

void register_pid_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
