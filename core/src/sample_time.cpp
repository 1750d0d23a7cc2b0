#include "blockflow/sample_time.h"

#include <cmath>
#include <sstream>

#include "blockflow/error.h"

namespace blockflow {
namespace {

// When 1/step is an integer (1 ms, 0.1 s, ...), k / rate is the correctly rounded k*step:
// hit times then print as written (0.003, not 0.0030000000000000001).
double grid_point(std::int64_t k, double step) {
  const double rate = 1.0 / step;
  const double rounded = std::round(rate);
  if (rounded >= 1 && std::abs(rate - rounded) <= 1e-9 * rounded) {
    return static_cast<double>(k) / rounded;
  }
  return static_cast<double>(k) * step;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

}  // namespace

SampleTime SampleTime::discrete(double period, double offset) {
  if (!(period > 0) || !std::isfinite(period)) {
    throw BlockError("sample time must be positive (got " + number(period) + ")");
  }
  if (!(offset >= 0) || !(offset < period)) {
    throw BlockError("sample time offset must be in [0, period) (got " + number(offset) + ")");
  }
  return SampleTime(Kind::kDiscrete, period, offset);
}

SampleTime SampleTime::from_parameter(const Eigen::VectorXd& value) {
  if (value.size() < 1 || value.size() > 2) {
    throw BlockError("sample time is PERIOD or PERIOD, OFFSET");
  }
  if (value.size() == 1 && value[0] == -1) return inherited();
  if (value.size() == 1 && value[0] == 0) return continuous();
  return discrete(value[0], value.size() == 2 ? value[1] : 0.0);
}

SampleTime SampleTime::periodic(const Eigen::VectorXd& value) {
  if (value.size() < 1 || value.size() > 2 || !(value[0] > 0)) {
    throw BlockError("sample_time must be a positive period, or PERIOD, OFFSET");
  }
  return discrete(value[0], value.size() == 2 ? value[1] : 0.0);
}

double SampleTime::grid_time(std::int64_t k, double period, double offset) {
  return grid_point(k, period) + offset;
}

double uniform_grid_time(std::int64_t k, double step) {
  return grid_point(k, step);
}

std::int64_t SampleTime::first_hit_at_or_after(double t) const {
  std::int64_t k = static_cast<std::int64_t>(std::floor((t - offset_) / period_));
  if (k < 0) k = 0;
  while (hit_time(k) < t && !same_time(hit_time(k), t)) ++k;
  while (k > 0 && (hit_time(k - 1) >= t || same_time(hit_time(k - 1), t))) --k;
  return k;
}

std::string SampleTime::to_string() const {
  switch (kind_) {
    case Kind::kContinuous:
      return "continuous";
    case Kind::kInherited:
      return "inherited";
    case Kind::kConstant:
      return "constant";
    case Kind::kDiscrete:
      return offset_ == 0 ? "discrete " + number(period_)
                          : "discrete " + number(period_) + " offset " + number(offset_);
  }
  return "?";
}

}  // namespace blockflow
