// Figures of merit of a run, declared in a diagram:
//   <metric name="ss_max_error" signal="e" reduce="max_abs" from="10"/>
// A metric samples its signal at every major step inside its window [from, to] and reduces
// the samples as it goes (nothing is stored):
//   max, min, max_abs, final     over the samples
//   mean, rms                    averages over time: the integral over the window / its length
//   iae, ise, itae               the integrals of |e|, e^2 and t |e| over the window
// Integrals use the trapezoidal rule between major steps for a continuous signal, and the
// held value for a discrete one (exact for its staircase).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace blockflow {

enum class Reduction { kMax, kMin, kMaxAbs, kMean, kRms, kFinal, kIae, kIse, kItae };

std::optional<Reduction> parse_reduction(std::string_view text);
std::string_view reduction_name(Reduction reduction);
// "max, min, max_abs, ...": for error messages.
std::string reduction_names();

class MetricAccumulator {
 public:
  // `held`: the signal is piecewise constant between samples (a discrete block's output).
  MetricAccumulator(Reduction reduction, double from, double to, bool held);

  // Samples come in time order; a second one at the same time is ignored.
  void add(double t, double v);
  // NaN when no sample fell inside the window (or, for a time average, the window holds a
  // single instant).
  double value() const;

 private:
  Reduction reduction_;
  double from_, to_;
  bool held_;
  long samples_ = 0;
  double first_t_ = 0, last_t_ = 0, last_v_ = 0;
  double max_ = 0, min_ = 0, max_abs_ = 0;
  double integral_ = 0;  // of v, |v|, v^2 or t|v|, as the reduction needs
};

struct MetricValue {
  std::string name;
  double value = 0;
};

}  // namespace blockflow
