#include "noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include "elementwise.h"

#include "blockflow/error.h"
#include "blockflow/text.h"
#include "sources.h"

namespace blockflow::blocks {

namespace noise {

// The round: two 32x32 -> 64-bit products, their halves crossed with the other words and
// the key (Salmon et al., "Parallel random numbers: as easy as 1, 2, 3", SC'11; the
// constants are Random123's PHILOX_M4x32_0/1 and PHILOX_W32_0/1). The key is bumped before
// rounds 2 to 10.
std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> c,
                                           std::array<std::uint32_t, 2> key) {
  constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;
  constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    if (round > 0) {
      key[0] += kW0;
      key[1] += kW1;
    }
    const std::uint64_t p0 = std::uint64_t{kM0} * c[0];
    const std::uint64_t p1 = std::uint64_t{kM1} * c[2];
    c = {static_cast<std::uint32_t>(p1 >> 32) ^ c[1] ^ key[0], static_cast<std::uint32_t>(p1),
         static_cast<std::uint32_t>(p0 >> 32) ^ c[3] ^ key[1], static_cast<std::uint32_t>(p0)};
  }
  return c;
}

namespace {

std::array<std::uint32_t, 4> words(std::uint32_t seed, std::uint32_t element, std::uint64_t k,
                                   Stream stream) {
  return philox4x32_10({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k >> 32), element,
                        static_cast<std::uint32_t>(stream)},
                       {seed, 0});
}

// The top 53 bits of two words, as a whole number below 2^53.
double top53(std::uint32_t high, std::uint32_t low) {
  return static_cast<double>(((std::uint64_t{high} << 32) | low) >> 11);
}

constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;

}  // namespace

double uniform(std::uint32_t seed, std::uint32_t element, std::uint64_t k) {
  const auto w = words(seed, element, k, Stream::kUniform);
  return top53(w[0], w[1]) * kTwoToMinus53;
}

// Box-Muller, the cosine half: u1 in (0, 1] (never 0, whose log is -inf), u2 in [0, 1).
double gaussian(std::uint32_t seed, std::uint32_t element, std::uint64_t k) {
  const auto w = words(seed, element, k, Stream::kGaussian);
  const double u1 = (top53(w[0], w[1]) + 1) * kTwoToMinus53;
  const double u2 = top53(w[2], w[3]) * kTwoToMinus53;
  return std::sqrt(-2 * log_unit(u1)) * cos_2pi(u2);
}

// x = m * 2^e with m in [sqrt(1/2), sqrt(2)), then ln m = 2 atanh(s), s = (m - 1)/(m + 1),
// |s| < 0.172, by its series to s^23 (the next term is below 1e-20). ln 2 is split as
// fdlibm's: its high part has 32 bits, so that e * ln2_hi is exact.
double log_unit(double x) {
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kSqrtHalf = 0.70710678118654752440;
  int e = 0;
  double m = std::frexp(x, &e);  // exact; m in [1/2, 1)
  if (m < kSqrtHalf) {
    m *= 2;  // exact
    --e;
  }
  const double s = (m - 1) / (m + 1);  // m - 1 exact (Sterbenz)
  const double s2 = s * s;
  double p = 1.0 / 23;
  for (int n = 21; n >= 1; n -= 2) p = p * s2 + 1.0 / n;
  return e * kLn2Hi + (2 * s * p + e * kLn2Lo);
}

namespace {

// Taylor series on |x| <= pi/4, by Horner's rule: the first omitted terms are below 1e-19.
double sin_small(double x) {
  const double x2 = x * x;
  double p = -1.0 / 1307674368000.0;  // -1/15!
  p = p * x2 + 1.0 / 6227020800.0;    // 1/13!
  p = p * x2 - 1.0 / 39916800.0;      // -1/11!
  p = p * x2 + 1.0 / 362880.0;        // 1/9!
  p = p * x2 - 1.0 / 5040.0;
  p = p * x2 + 1.0 / 120.0;
  p = p * x2 - 1.0 / 6.0;
  return x + x * x2 * p;
}

double cos_small(double x) {
  const double x2 = x * x;
  double p = 1.0 / 6402373705728000.0;  // 1/18!
  p = p * x2 - 1.0 / 20922789888000.0;  // -1/16!
  p = p * x2 + 1.0 / 87178291200.0;     // 1/14!
  p = p * x2 - 1.0 / 479001600.0;       // -1/12!
  p = p * x2 + 1.0 / 3628800.0;         // 1/10!
  p = p * x2 - 1.0 / 40320.0;
  p = p * x2 + 1.0 / 720.0;
  p = p * x2 - 1.0 / 24.0;
  p = p * x2 + 0.5;
  return 1 - x2 * p;
}

}  // namespace

// 2*pi*u = q*pi/2 + x with q whole and |x| <= pi/4, the reduction done on u, where it is
// exact: 4u - floor(4u) loses nothing.
double cos_2pi(double u) {
  constexpr double kHalfPi = 1.57079632679489661923;
  const double v = 4 * u;
  double q = std::floor(v);
  double r = v - q;  // in [0, 1)
  if (r > 0.5) {
    r -= 1;  // exact (Sterbenz)
    q += 1;
  }
  const double x = r * kHalfPi;
  switch (static_cast<int>(q) & 3) {
    case 0:
      return cos_small(x);
    case 1:
      return -sin_small(x);
    case 2:
      return -cos_small(x);
    default:
      return sin_small(x);
  }
}

}  // namespace noise

namespace {

void check_finite(const Eigen::VectorXd& v, const char* name) {
  for (double x : v) {
    if (!std::isfinite(x))
      throw BlockError(std::string(name) + " must be finite, not " + number_text(x));
  }
}

void check_at_least_zero(const Eigen::VectorXd& v, const char* name) {
  for (double x : v) {
    if (!(x >= 0) || !std::isfinite(x)) {
      throw BlockError(std::string(name) + " must be finite and >= 0, not " + number_text(x));
    }
  }
}

}  // namespace

std::vector<std::uint32_t> RandomSource::seeds(const Eigen::VectorXd& seed, int width) {
  for (double s : seed) {
    if (!(s >= 0 && s <= 4294967295.0 && s == std::floor(s))) {
      throw BlockError("seed must be a whole number from 0 to 4294967295, not " + number_text(s));
    }
  }
  std::vector<std::uint32_t> out(width);
  for (int i = 0; i < width; ++i) out[i] = static_cast<std::uint32_t>(at(seed, i));
  return out;
}

RandomSource::RandomSource(noise::Stream stream, SampleTime sample_time, Elements elements)
    : stream_(stream), e_(std::move(elements)) {
  declare_output("y", static_cast<int>(e_.seed.size()), DependsOn::nothing());
  declare_sample_time(sample_time);
}

void RandomSource::output(Context& c) const {
  const auto k = static_cast<std::uint64_t>(c.discrete_state()[0]);
  auto y = c.output(0);
  for (int i = 0; i < static_cast<int>(e_.seed.size()); ++i) {
    const auto element = static_cast<std::uint32_t>(i);
    const double draw = stream_ == noise::Stream::kUniform
                            ? noise::uniform(e_.seed[i], element, k)
                            : noise::gaussian(e_.seed[i], element, k);
    y[i] = std::min(e_.offset[i] + e_.scale[i] * draw, e_.upper[i]);
  }
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One value, or one per element, as `width` of them.
Eigen::VectorXd expand(const Eigen::VectorXd& v, int width) {
  Eigen::VectorXd out(width);
  for (int i = 0; i < width; ++i) out[i] = at(v, i);
  return out;
}

}  // namespace

// Checked in the order the parameters are written, so that the first bad one is named.
RandomNumber::RandomNumber(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance,
                           const Eigen::VectorXd& seed, SampleTime sample_time)
    : RandomSource(noise::Stream::kGaussian, sample_time, [&] {
        const int n = common_length({&mean, &variance, &seed}, {"mean", "variance", "seed"});
        check_finite(mean, "mean");
        check_at_least_zero(variance, "variance");
        return Elements{expand(mean, n), expand(variance, n).cwiseSqrt(),
                        Eigen::VectorXd::Constant(n, kInfinity), seeds(seed, n)};
      }()) {}

UniformRandomNumber::UniformRandomNumber(const Eigen::VectorXd& minimum,
                                         const Eigen::VectorXd& maximum,
                                         const Eigen::VectorXd& seed, SampleTime sample_time)
    : RandomSource(noise::Stream::kUniform, sample_time, [&] {
        const int n = common_length({&minimum, &maximum, &seed}, {"minimum", "maximum", "seed"});
        check_finite(minimum, "minimum");
        check_finite(maximum, "maximum");
        const Eigen::VectorXd a = expand(minimum, n), b = expand(maximum, n);
        for (int i = 0; i < n; ++i) {
          if (!(a[i] <= b[i])) {
            throw BlockError("minimum must be <= maximum, not " + number_text(a[i]) + " > " +
                             number_text(b[i]));
          }
          if (!std::isfinite(b[i] - a[i])) {
            throw BlockError("maximum - minimum overflows: " + number_text(b[i]) + " - " +
                             number_text(a[i]));
          }
        }
        return Elements{a, b - a, b, seeds(seed, n)};
      }()) {}

// sqrt(power / period): the standard deviation of a sample that has power spectral density
// `power` when held for one period (Simulink's Band-Limited White Noise).
BandLimitedWhiteNoise::BandLimitedWhiteNoise(const Eigen::VectorXd& power, SampleTime sample_time,
                                             const Eigen::VectorXd& seed)
    : RandomSource(noise::Stream::kGaussian, sample_time, [&] {
        const int n = common_length({&power, &seed}, {"power", "seed"});
        check_at_least_zero(power, "power");
        return Elements{Eigen::VectorXd::Zero(n),
                        (expand(power, n) / sample_time.period()).cwiseSqrt(),
                        Eigen::VectorXd::Constant(n, kInfinity), seeds(seed, n)};
      }()) {}

void register_noise_blocks(BlockRegistry& registry) {
  using K = ParameterKind;
  const ParameterSpec sample_time{"sample_time", K::kVector, std::nullopt,
                                  "period [s], or PERIOD, OFFSET: a new sample at each hit"};
  registry.add({"RandomNumber",
                "Gaussian noise: y = mean + sqrt(variance)*N(0,1), a new sample at each hit, "
                "reproducible from its seed",
                {{"mean", K::kVector, "0", "mean, one or one per element"},
                 {"variance", K::kVector, "1", "variance (>= 0), one or one per element"},
                 {"seed", K::kVector, "0",
                  "whole number 0 to 2^32-1, one or one per element; the same seed gives the "
                  "same numbers"},
                 sample_time},
                {},
                {{"y", "the sample, held until the next hit; elements independent"}},
                [](const ParameterValues& p) {
                  return std::make_unique<RandomNumber>(
                      p.vector("mean"), p.vector("variance"), p.vector("seed"),
                      SampleTime::periodic(p.vector("sample_time")));
                }});
  registry.add({"UniformRandomNumber",
                "uniform noise between minimum and maximum, a new sample at each hit, "
                "reproducible from its seed",
                {{"minimum", K::kVector, "-1", "lower bound, one or one per element"},
                 {"maximum", K::kVector, "1", "upper bound (>= minimum), one or one per element"},
                 {"seed", K::kVector, "0",
                  "whole number 0 to 2^32-1, one or one per element; the same seed gives the "
                  "same numbers"},
                 sample_time},
                {},
                {{"y", "the sample, minimum <= y <= maximum, held until the next hit"}},
                [](const ParameterValues& p) {
                  return std::make_unique<UniformRandomNumber>(
                      p.vector("minimum"), p.vector("maximum"), p.vector("seed"),
                      SampleTime::periodic(p.vector("sample_time")));
                }});
  registry.add({"BandLimitedWhiteNoise",
                "white noise of power spectral density `power` for a continuous system: "
                "Gaussian samples of variance power/period, held between hits",
                {{"power", K::kVector, "0.1", "noise power (PSD height, >= 0) [units^2/Hz]"},
                 sample_time,
                 {"seed", K::kVector, "23341",
                  "whole number 0 to 2^32-1, one or one per element; the same seed gives the "
                  "same numbers as RandomNumber's, scaled"}},
                {},
                {{"y", "the sample, held until the next hit; elements independent"}},
                [](const ParameterValues& p) {
                  return std::make_unique<BandLimitedWhiteNoise>(
                      p.vector("power"), SampleTime::periodic(p.vector("sample_time")),
                      p.vector("seed"));
                }});
}

}  // namespace blockflow::blocks
