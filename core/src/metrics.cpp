#include "blockflow/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace blockflow {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

constexpr std::array<std::pair<Reduction, std::string_view>, 14> kNames{{
    {Reduction::kMax, "max"},
    {Reduction::kMin, "min"},
    {Reduction::kMaxAbs, "max_abs"},
    {Reduction::kMean, "mean"},
    {Reduction::kRms, "rms"},
    {Reduction::kFinal, "final"},
    {Reduction::kIae, "iae"},
    {Reduction::kIse, "ise"},
    {Reduction::kItae, "itae"},
    {Reduction::kRiseTime, "rise_time"},
    {Reduction::kSettlingTime, "settling_time"},
    {Reduction::kOvershoot, "overshoot"},
    {Reduction::kPeakTime, "peak_time"},
    {Reduction::kSteadyStateError, "steady_state_error"},
}};

// Brent's method (Brent 1973, "localmin"): a minimum of f on [a, b], to a tolerance in t
// of sqrt(eps) relative, so that the value is within about eps of the minimum's.
template <typename F>
std::pair<double, double> brent_minimum(F f, double a, double b) {
  const double golden = (3 - std::sqrt(5.0)) / 2;
  const double relative = 1.5e-8;
  const double absolute = 1e-12 * (b - a);
  double x = a + golden * (b - a);
  double w = x, v = x;
  double fx = f(x);
  double fw = fx, fv = fx;
  double d = 0, e = 0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double m = (a + b) / 2;
    const double tol = relative * std::abs(x) + absolute;
    const double tol2 = 2 * tol;
    if (std::abs(x - m) <= tol2 - (b - a) / 2) break;
    double p = 0, q = 0, r = 0;
    if (std::abs(e) > tol) {  // try a parabola through x, w and v
      r = (x - w) * (fx - fv);
      q = (x - v) * (fx - fw);
      p = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) {
        p = -p;
      } else {
        q = -q;
      }
      r = e;
      e = d;
    }
    if (std::abs(p) < std::abs(q * r / 2) && p > q * (a - x) && p < q * (b - x)) {
      d = p / q;
      const double u = x + d;
      if (u - a < tol2 || b - u < tol2) d = x < m ? tol : -tol;
    } else {  // a golden-section step into the larger part
      e = (x < m ? b : a) - x;
      d = golden * e;
    }
    const double u = x + (std::abs(d) >= tol ? d : (d > 0 ? tol : -tol));
    const double fu = f(u);
    if (fu <= fx) {
      (u < x ? b : a) = x;
      v = w, fv = fw;
      w = x, fw = fx;
      x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw;
        w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  return {x, fx};
}

// A root of f in (a, b), where f(a) = fa and f(b) = fb have opposite signs (Illinois).
template <typename F>
double root_between(F f, double a, double fa, double b, double fb) {
  int kept = 0;
  for (int iteration = 0; iteration < 100 && b - a > 1e-15 * std::max(1.0, std::abs(a));
       ++iteration) {
    double c = b - fb * (b - a) / (fb - fa);
    if (!(c > a && c < b)) c = (a + b) / 2;
    const double fc = f(c);
    if (fc == 0) return c;
    if ((fc < 0) == (fb < 0)) {
      b = c, fb = fc;
      if (kept == -1) fa /= 2;
      kept = -1;
    } else {
      a = c, fa = fc;
      if (kept == 1) fb /= 2;
      kept = 1;
    }
  }
  return (a + b) / 2;
}

// The quarters of [a, b]: t_k = a + k (b - a) / 4.
double quarter(double a, double b, int k) {
  return k == 4 ? b : a + k * (b - a) / 4;
}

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

std::vector<std::string> all_reduction_names() {
  std::vector<std::string> names;
  for (const auto& [reduction, name] : kNames) names.emplace_back(name);
  return names;
}

std::string reduction_names() {
  std::string names;
  for (const auto& [reduction, name] : kNames) {
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names;
}

bool takes_target(Reduction r) {
  return r == Reduction::kRiseTime || r == Reduction::kSettlingTime || r == Reduction::kOvershoot ||
         r == Reduction::kPeakTime || r == Reduction::kSteadyStateError;
}
std::string target_reduction_names() {
  std::string names;
  for (const auto& [reduction, name] : kNames) {
    if (!takes_target(reduction)) continue;
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names;
}

bool needs_target(Reduction r) {
  return r == Reduction::kSteadyStateError;
}
bool takes_band(Reduction r) {
  return r == Reduction::kSettlingTime;
}

MetricAccumulator::MetricAccumulator(const MetricSpec& spec) : spec_(spec) {}

bool MetricAccumulator::integrates() const {
  switch (spec_.reduction) {
    case Reduction::kMean:
    case Reduction::kRms:
    case Reduction::kIae:
    case Reduction::kIse:
    case Reduction::kItae:
      return true;
    default:
      return false;
  }
}

bool MetricAccumulator::tracks_extremes() const {
  switch (spec_.reduction) {
    case Reduction::kMax:
    case Reduction::kMin:
    case Reduction::kMaxAbs:
    case Reduction::kOvershoot:
    case Reduction::kPeakTime:
      return true;
    default:
      return false;
  }
}

bool MetricAccumulator::keeps_trajectory() const {
  return spec_.reduction == Reduction::kRiseTime || spec_.reduction == Reduction::kSettlingTime;
}

bool MetricAccumulator::uses_steps() const {
  return !spec_.held;
}

bool MetricAccumulator::wants_step(double t0, double t1) const {
  if (spec_.held) return false;
  if (integrates() || tracks_extremes() || keeps_trajectory()) {
    return spec_.from < t1 && spec_.to > t0;
  }
  return spec_.to > t0 && spec_.to < t1;  // the last value is the one at `to`
}

double MetricAccumulator::integrand(double t, double v) const {
  switch (spec_.reduction) {
    case Reduction::kMean:
      return v;
    case Reduction::kRms:
    case Reduction::kIse:
      return v * v;
    case Reduction::kIae:
      return std::abs(v);
    case Reduction::kItae:
      return t * std::abs(v);
    default:
      return 0.0;
  }
}

void MetricAccumulator::point(double t, double v) {
  if (v > max_) max_ = v, max_t_ = t;
  if (v < min_) min_ = v, min_t_ = t;
  if (keeps_trajectory()) trajectory_.push_back({t, v});
}

void MetricAccumulator::add(double t, double v) {
  if (t < spec_.from || t > spec_.to) return;
  if (samples_ > 0 && t <= last_t_) {
    // The same instant again: already counted, unless an event changed the value there
    // (its second row, docs/events.md): what follows starts from the value after it, and
    // the extremes see both sides (an integral spans no time between them).
    if (t == last_t_ && v != last_v_) {
      point(t, v);
      last_v_ = v;
    }
    return;
  }
  if (samples_ == 0) {
    first_t_ = t;
    first_v_ = v;
    max_ = min_ = v;
    max_t_ = min_t_ = t;
  } else if (t > covered_to_ && integrates()) {
    const double dt = t - last_t_;
    if (spec_.held) {
      // The value sampled at last_t_ held until t; for itae, t |v| integrates exactly.
      integral_ += spec_.reduction == Reduction::kItae
                       ? std::abs(last_v_) * (t * t - last_t_ * last_t_) / 2
                       : integrand(last_t_, last_v_) * dt;
    } else {
      integral_ += (integrand(last_t_, last_v_) + integrand(t, v)) * dt / 2;
    }
  }
  point(t, v);
  ++samples_;
  last_t_ = t;
  last_v_ = v;
}

double MetricAccumulator::boole(double a, double b, const std::array<double, 5>& f) const {
  double sum = 0;
  constexpr std::array<double, 5> kWeights{7, 32, 12, 32, 7};
  for (int k = 0; k < 5; ++k) sum += kWeights[k] * integrand(quarter(a, b, k), f[k]);
  return sum * (b - a) / 90;
}

double MetricAccumulator::integral_over(double a, double b, const std::array<double, 5>& f,
                                        const Signal& at) const {
  const bool kinks = spec_.reduction == Reduction::kIae || spec_.reduction == Reduction::kItae;
  // |e| turns where e changes sign: integrated piece by piece, each piece smooth. At most
  // one root between two quarters: the ends of at most five pieces, on the stack (this runs
  // at every step).
  std::array<double, 6> ends{a};
  std::size_t count = 1;
  for (int k = 0; kinks && k < 4; ++k) {
    if ((f[k] < 0 && f[k + 1] > 0) || (f[k] > 0 && f[k + 1] < 0)) {
      ends[count++] = root_between(at, quarter(a, b, k), f[k], quarter(a, b, k + 1), f[k + 1]);
    }
  }
  if (count == 1) return boole(a, b, f);
  ends[count++] = b;
  double sum = 0;
  for (std::size_t p = 0; p + 1 < count; ++p) {
    const double lo = ends[p], hi = ends[p + 1];
    std::array<double, 5> g{};
    g[0] = p == 0 ? f[0] : 0.0;  // zero at a root: |e| is 0 there
    g[4] = p + 2 == count ? f[4] : 0.0;
    for (int k = 1; k < 4; ++k) g[k] = at(quarter(lo, hi, k));
    sum += boole(lo, hi, g);
  }
  return sum;
}

void MetricAccumulator::refine_extremes(double a, double b, const std::array<double, 5>& f,
                                        const Signal& at) {
  const bool maximum = spec_.reduction != Reduction::kMin;
  const bool minimum = spec_.reduction != Reduction::kMax;
  // sense +1: a maximum; -1: a minimum (of -v).
  for (const double sense : {1.0, -1.0}) {
    if ((sense > 0 && !maximum) || (sense < 0 && !minimum)) continue;
    int best = 0;
    for (int k = 1; k < 5; ++k) {
      if (sense * f[k] > sense * f[best]) best = k;
    }
    // The parabola through three quarters around the best: does the signal peak beside it,
    // above the extreme so far? Only then is the peak located (a monotone stretch is not).
    const int k0 = std::clamp(best - 1, 0, 2);
    const double y0 = sense * f[k0], y1 = sense * f[k0 + 1], y2 = sense * f[k0 + 2];
    const double curvature = y0 - 2 * y1 + y2;
    if (!(curvature < 0)) continue;
    const double vertex = k0 + 1 + (y0 - y2) / (2 * curvature);  // in quarters
    const int lo = std::max(0, best - 1), hi = std::min(4, best + 1);
    if (!(vertex > lo && vertex < hi)) continue;
    const double peak = y1 - (y2 - y0) * (y2 - y0) / (8 * curvature);
    const double so_far = sense > 0 ? max_ : -min_;
    if (!(peak > so_far)) continue;
    const auto [t, g] = brent_minimum([&](double time) { return -sense * at(time); },
                                      quarter(a, b, lo), quarter(a, b, hi));
    const double v = -sense * g;
    if (sense > 0 && v > max_) max_ = v, max_t_ = t;
    if (sense < 0 && v < min_) min_ = v, min_t_ = t;
  }
}

void MetricAccumulator::add_step(double t0, double t1, const std::array<double, 4>& quarters,
                                 const Signal& at) {
  if (!wants_step(t0, t1)) return;
  if (!(integrates() || tracks_extremes() || keeps_trajectory())) {
    if (samples_ == 0) {  // the window lies inside the step
      first_t_ = std::max(t0, spec_.from);
      first_v_ = at(first_t_);
    }
    last_t_ = spec_.to;
    last_v_ = at(spec_.to);
    ++samples_;
    return;
  }
  const double a = std::max(t0, spec_.from), b = std::min(t1, spec_.to);
  if (!(a < b)) return;
  // The signal at the quarters of the part [a, b] of the step inside the window.
  std::array<double, 5> f{};
  if (a == t0 && b == t1) {
    f[0] = samples_ > 0 && last_t_ == t0 ? last_v_ : at(t0);
    std::copy(quarters.begin(), quarters.end(), f.begin() + 1);
  } else {
    for (int k = 0; k < 5; ++k) f[k] = at(quarter(a, b, k));
  }
  if (samples_ == 0) {  // the window starts inside the step
    first_t_ = last_t_ = a;
    first_v_ = last_v_ = f[0];
    max_ = min_ = f[0];
    max_t_ = min_t_ = a;
    point(a, f[0]);
    samples_ = 1;
  }
  for (int k = 1; k < 5; ++k) point(quarter(a, b, k), f[k]);
  if (integrates()) integral_ += integral_over(a, b, f, at);
  if (tracks_extremes()) refine_extremes(a, b, f, at);
  covered_to_ = b;
  if (b < t1) {  // the window ends inside the step: no later sample counts
    last_t_ = b;
    last_v_ = f[4];
    ++samples_;
  }
}

double MetricAccumulator::final_value() const {
  return spec_.target.value_or(last_v_);
}

double MetricAccumulator::crossing(std::size_t i, double level) const {
  const Sample& p = trajectory_[i];
  const Sample& q = trajectory_[i + 1];
  // Held: the value jumps at the next sample. Two samples at one instant: a jump there.
  if (spec_.held || !(q.t > p.t)) return q.t;
  // The cubic (or, at the ends of a stretch, the quadratic or line) through the samples
  // around the interval: of the order of the samples' spacing to the fourth.
  std::vector<Sample> points{p, q};
  if (i >= 1 && trajectory_[i - 1].t < p.t) points.insert(points.begin(), trajectory_[i - 1]);
  if (i + 2 < trajectory_.size() && trajectory_[i + 2].t > q.t)
    points.push_back(trajectory_[i + 2]);
  auto value = [&](double t) {
    double sum = 0;
    for (std::size_t j = 0; j < points.size(); ++j) {
      double basis = 1;
      for (std::size_t k = 0; k < points.size(); ++k) {
        if (k != j) basis *= (t - points[k].t) / (points[j].t - points[k].t);
      }
      sum += basis * points[j].v;
    }
    return sum - level;
  };
  double lo = p.t, hi = q.t;
  const bool rising = value(hi) > value(lo);
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(lo));
       ++iteration) {
    const double mid = (lo + hi) / 2;
    ((value(mid) < 0) == rising ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

double MetricAccumulator::first_reaching(double level, double sense, std::size_t from) const {
  for (std::size_t k = from; k < trajectory_.size(); ++k) {
    if (sense * (trajectory_[k].v - level) >= 0) {
      return k == from ? trajectory_[k].t : crossing(k - 1, level);
    }
  }
  return kNone;
}

double MetricAccumulator::value() const {
  if (samples_ == 0) return kNone;
  const double length = last_t_ - first_t_;
  const double step = final_value() - first_v_;  // of a step response
  switch (spec_.reduction) {
    case Reduction::kMax:
      return max_;
    case Reduction::kMin:
      return min_;
    case Reduction::kMaxAbs:
      return std::max(std::abs(max_), std::abs(min_));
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
    case Reduction::kSteadyStateError:
      return spec_.target ? *spec_.target - last_v_ : kNone;
    case Reduction::kOvershoot:
      if (step == 0) return kNone;
      return 100 * std::max(0.0, step > 0 ? max_ - final_value() : final_value() - min_) /
             std::abs(step);
    case Reduction::kPeakTime:
      if (step == 0) return kNone;
      return (step > 0 ? max_t_ : min_t_) - first_t_;
    case Reduction::kRiseTime: {
      if (step == 0) return kNone;
      const double sense = step > 0 ? 1 : -1;
      const double t10 = first_reaching(first_v_ + 0.1 * step, sense, 0);
      const double t90 = first_reaching(first_v_ + 0.9 * step, sense, 0);
      return t90 - t10;  // NaN if either is never reached
    }
    case Reduction::kSettlingTime: {
      if (step == 0) return kNone;
      const double yf = final_value();
      const double band = spec_.band * std::abs(step);
      std::size_t last_out = trajectory_.size();
      for (std::size_t k = trajectory_.size(); k-- > 0;) {
        if (std::abs(trajectory_[k].v - yf) > band) {
          last_out = k;
          break;
        }
      }
      if (last_out == trajectory_.size()) return 0;          // inside the band throughout
      if (last_out + 1 == trajectory_.size()) return kNone;  // still outside at the end
      const double edge = yf + (trajectory_[last_out].v > yf ? band : -band);
      return crossing(last_out, edge) - first_t_;
    }
  }
  return kNone;
}

}  // namespace blockflow
