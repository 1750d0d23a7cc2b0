// Figures of merit of a run, declared in a diagram:
//   <metric name="ss_max_error" signal="e" reduce="max_abs" from="10"/>
//   <metric name="ts" signal="y" reduce="settling_time" band="0.05" target="1"/>
// A metric reduces its signal over its window [from, to] as the run goes:
//   max, min, max_abs, final     the extremes, and the last value
//   mean, rms                    averages over time: the integral over the window / its length
//   iae, ise, itae               the integrals of |e|, e^2 and t |e| over the window
//   rise_time                    from 10 % to 90 % of the step from the window's first value
//                                y0 to the final value yf (the signal's last, or target=)
//   settling_time                from the window's start to the last time |y - yf| leaves
//                                band (default 0.02) times |yf - y0|
//   overshoot                    how far the signal goes past yf, in percent of |yf - y0|
//   peak_time                    from the window's start to the extreme past yf
//   steady_state_error           target - the signal's last value (target= required)
//
// Where the signal is known between major steps (an error-controlled solver's dense
// output, or a model without continuous states), each step is reduced over its inside too
// (add_step): an extreme inside it is located (Brent's method on the signal itself), an
// integral is taken by Boole's rule on its quarters (order 6), split where |e| turns, and
// the window's ends fall where they are written, not at the nearest step. Elsewhere
// (fixed-step solvers) the samples are the major steps: extremes are theirs, integrals the
// trapezoid between them. A discrete signal is held between its hits: its integrals are
// exact. docs/diagram-format.md gives the accuracy of each.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

enum class Reduction {
  kMax,
  kMin,
  kMaxAbs,
  kMean,
  kRms,
  kFinal,
  kIae,
  kIse,
  kItae,
  kRiseTime,
  kSettlingTime,
  kOvershoot,
  kPeakTime,
  kSteadyStateError,
};

std::optional<Reduction> parse_reduction(std::string_view text);
std::string_view reduction_name(Reduction reduction);
// Every reduction's name, in order.
std::vector<std::string> all_reduction_names();
// "max, min, max_abs, ...": for error messages.
std::string reduction_names();
// What a reduction is measured against: the step-response ones take target= (and
// steady_state_error needs it), settling_time alone takes band=.
bool takes_target(Reduction reduction);
// "rise_time, settling_time, ...": those that take target=, for error messages.
std::string target_reduction_names();
bool needs_target(Reduction reduction);
bool takes_band(Reduction reduction);

struct MetricSpec {
  Reduction reduction = Reduction::kMax;
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  bool held = false;             // piecewise constant between samples (a discrete block's output)
  double band = 0.02;            // settling_time: the band, a fraction of |yf - y0|
  std::optional<double> target;  // the step's final value; none: the signal's last
};

class MetricAccumulator {
 public:
  explicit MetricAccumulator(const MetricSpec& spec);

  // A sample at a major step. Samples come in time order; a second one at the same time is
  // ignored, unless a step added before it ended there (a value after a switch).
  void add(double t, double v);

  // The signal on the step (t0, t1] just taken, before add(t1, ...): `quarters` its values
  // at t0 + k (t1 - t0) / 4 for k = 1..4 (the last one its limit from the left at t1), and
  // `at(t)` its value at any t in [t0, t1]. Its value at t0 is the one add() was given.
  // (A caller at every step passes std::ref of its callable: no allocation.)
  using Signal = std::function<double(double)>;
  void add_step(double t0, double t1, const std::array<double, 4>& quarters, const Signal& at);
  // Whether add_step may change the value (never for a held signal).
  bool uses_steps() const;
  // Whether it would for the step (t0, t1]: the window overlaps it (final and
  // steady_state_error: the window ends inside it).
  bool wants_step(double t0, double t1) const;

  // NaN when no sample fell inside the window, or the value is undefined: a time average
  // over a single instant, a step response without a step (yf = y0) or that never gets
  // there (a rise never reaching 90 %, a response still outside its band at the end).
  double value() const;

 private:
  struct Sample {
    double t, v;
  };
  double integrand(double t, double v) const;
  bool integrates() const;
  bool tracks_extremes() const;
  bool keeps_trajectory() const;
  // A point of the signal inside the window: extremes and trajectory, not the integral.
  void point(double t, double v);
  // The integral over [a, b] from the values at its quarters (fa, then 3 inside, fb).
  double boole(double a, double b, const std::array<double, 5>& f) const;
  double integral_over(double a, double b, const std::array<double, 5>& f, const Signal& at) const;
  void refine_extremes(double a, double b, const std::array<double, 5>& f, const Signal& at);
  // The first time at or after trajectory sample `from_index` at which the signal reaches
  // `level` (sense +1: from below, -1: from above); NaN if never.
  double first_reaching(double level, double sense, std::size_t from_index) const;
  // Where the trajectory crosses `level` between samples i and i + 1.
  double crossing(std::size_t i, double level) const;
  double final_value() const;

  MetricSpec spec_;
  long samples_ = 0;
  double first_t_ = 0, first_v_ = 0, last_t_ = 0, last_v_ = 0;
  double covered_to_ = -std::numeric_limits<double>::infinity();  // integrated by add_step
  double max_ = 0, min_ = 0, max_t_ = 0, min_t_ = 0;
  double integral_ = 0;             // of v, |v|, v^2 or t|v|, as the reduction needs
  std::vector<Sample> trajectory_;  // rise_time and settling_time: the signal, in time order
};

struct MetricValue {
  std::string name;
  double value = 0;
};

}  // namespace blockflow

BLOCKFLOW_API_END
