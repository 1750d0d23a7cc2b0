#include "blockflow/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace blockflow {
namespace {

constexpr std::array<std::pair<Reduction, std::string_view>, 9> kNames{{
    {Reduction::kMax, "max"},
    {Reduction::kMin, "min"},
    {Reduction::kMaxAbs, "max_abs"},
    {Reduction::kMean, "mean"},
    {Reduction::kRms, "rms"},
    {Reduction::kFinal, "final"},
    {Reduction::kIae, "iae"},
    {Reduction::kIse, "ise"},
    {Reduction::kItae, "itae"},
}};

}  // namespace

std::optional<Reduction> parse_reduction(std::string_view text) {
  for (const auto& [reduction, name] : kNames) {
    if (name == text) return reduction;
  }
  return std::nullopt;
}

std::string_view reduction_name(Reduction reduction) {
  for (const auto& [r, name] : kNames) {
    if (r == reduction) return name;
  }
  return "?";
}

std::string reduction_names() {
  std::string names;
  for (const auto& [reduction, name] : kNames) {
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names;
}

MetricAccumulator::MetricAccumulator(Reduction reduction, double from, double to, bool held)
    : reduction_(reduction), from_(from), to_(to), held_(held) {}

void MetricAccumulator::add(double t, double v) {
  if (t < from_ || t > to_) return;
  if (samples_ > 0 && t <= last_t_) return;  // the same instant again: already counted
  if (samples_ == 0) {
    first_t_ = t;
    max_ = min_ = v;
    max_abs_ = std::abs(v);
  } else {
    max_ = std::max(max_, v);
    min_ = std::min(min_, v);
    max_abs_ = std::max(max_abs_, std::abs(v));
    // The integrand at both ends of the interval (last_t_, t].
    auto integrand = [this](double time, double value) {
      switch (reduction_) {
        case Reduction::kMean:
          return value;
        case Reduction::kRms:
        case Reduction::kIse:
          return value * value;
        case Reduction::kIae:
          return std::abs(value);
        case Reduction::kItae:
          return time * std::abs(value);
        default:
          return 0.0;
      }
    };
    const double dt = t - last_t_;
    if (held_) {
      // The value sampled at last_t_ held until t; for itae, t |v| integrates exactly.
      integral_ += reduction_ == Reduction::kItae
                       ? std::abs(last_v_) * (t * t - last_t_ * last_t_) / 2
                       : integrand(last_t_, last_v_) * dt;
    } else {
      integral_ += (integrand(last_t_, last_v_) + integrand(t, v)) * dt / 2;
    }
  }
  ++samples_;
  last_t_ = t;
  last_v_ = v;
}

double MetricAccumulator::value() const {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  if (samples_ == 0) return kNone;
  const double length = last_t_ - first_t_;
  switch (reduction_) {
    case Reduction::kMax:
      return max_;
    case Reduction::kMin:
      return min_;
    case Reduction::kMaxAbs:
      return max_abs_;
    case Reduction::kFinal:
      return last_v_;
    case Reduction::kMean:
      return length > 0 ? integral_ / length : kNone;
    case Reduction::kRms:
      return length > 0 ? std::sqrt(integral_ / length) : kNone;
    case Reduction::kIae:
    case Reduction::kIse:
    case Reduction::kItae:
      return integral_;
  }
  return kNone;
}

}  // namespace blockflow
