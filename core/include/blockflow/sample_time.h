// When a block runs: continuously, at periodic hits, once (constant), or as its drivers do.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "blockflow/export.h"

BLOCKFLOW_API_BEGIN

namespace blockflow {

class SampleTime {
 public:
  enum class Kind { kContinuous, kDiscrete, kInherited, kConstant };

  static SampleTime continuous() { return SampleTime(Kind::kContinuous, 0, 0); }
  static SampleTime inherited() { return SampleTime(Kind::kInherited, 0, 0); }
  static SampleTime constant() { return SampleTime(Kind::kConstant, 0, 0); }
  // Hits at t = k * period + offset, k = 0, 1, ...; period > 0 and 0 <= offset < period,
  // else BlockError.
  static SampleTime discrete(double period, double offset = 0);
  // A discrete block's `sample_time` parameter: "PERIOD" or "PERIOD, OFFSET", period > 0.
  static SampleTime periodic(const Eigen::VectorXd& value);
  // The same, or -1: inherited from what drives the block (Simulink's -1), or its triggered
  // subsystem's trigger; for a block whose behaviour does not depend on its period.
  static SampleTime periodic_or_inherited(const Eigen::VectorXd& value);

  Kind kind() const { return kind_; }
  bool is_discrete() const { return kind_ == Kind::kDiscrete; }
  bool is_continuous() const { return kind_ == Kind::kContinuous; }
  double period() const { return period_; }
  double offset() const { return offset_; }

  // The time of hit k, computed from k (never accumulated) so that hit times are exact
  // to the last bit and equal hits of different rates compare equal.
  double hit_time(std::int64_t k) const {
    if (divisor_ > 0) return static_cast<double>(k) / divisor_ + offset_;
    if (decimal_scale_ > 0) {
      return (static_cast<double>(k) * decimal_period_ + decimal_offset_) / decimal_scale_;
    }
    return static_cast<double>(k) * period_ + offset_;
  }
  // The first k whose hit is at or after t (within time_tolerance).
  std::int64_t first_hit_at_or_after(double t) const;

  std::string to_string() const;
  bool operator==(const SampleTime&) const = default;

 private:
  SampleTime(Kind kind, double period, double offset);

  Kind kind_;
  double period_;
  double offset_;
  // 1/period when that is a whole number (1 ms, 0.1 s, ...), else 0. Then k / divisor is
  // the correctly rounded k·period, and hit times print as written (0.003, not
  // 0.0030000000000000001).
  double divisor_;
  // Else, for a period and offset of a few decimals (0.3 s, 2.5 s, 0.15 s offset 0.05 s):
  // both times 10^d, whole numbers, and 10^d. Then (k·period·10^d + offset·10^d) / 10^d
  // divides exact integers, correctly rounded: 0.9, not 0.8999999999999999. 0 otherwise.
  double decimal_period_ = 0, decimal_offset_ = 0, decimal_scale_ = 0;
};

// Two times closer than this are the same instant (hits of different rates, the stop time).
inline double time_tolerance(double t) {
  const double scale = t < 0 ? -t : t;
  return 1e-12 * (scale > 1 ? scale : 1);
}
inline bool same_time(double a, double b) {
  const double d = a - b;
  return (d < 0 ? -d : d) <= time_tolerance(a);
}

}  // namespace blockflow

BLOCKFLOW_API_END
