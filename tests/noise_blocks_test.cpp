// The random sources (blocks/noise.h): the generator against Random123's published vectors,
// its hand-written logarithm and cosine against the C library's, each block's ports, held
// samples and parameter errors, its first samples pinned to the bit (a platform, compiler or
// refactoring that changes one fails here), reproducibility through the engine, and the
// statistics of 200 000 samples against their 99 % bounds, computed here.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "noise.h"
#include "support.h"

using namespace blockflow;
using namespace blockflow::testing;
using blocks::BandLimitedWhiteNoise;
using blocks::RandomNumber;
using blocks::UniformRandomNumber;

namespace {

Eigen::VectorXd v(std::initializer_list<double> values) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) out[i++] = x;
  return out;
}

SampleTime every(double period) {
  return SampleTime::discrete(period);
}

// Samples 0 .. n-1 of one output element, as the engine makes them: output at each hit, then
// update.
std::vector<double> draw(Block& block, int n, int element = 0) {
  BlockHarness h(block, {});
  h.initialize();
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    h.output();
    out.push_back(h.value(0, element));
    h.update();
  }
  return out;
}

struct Moments {
  double mean = 0, variance = 0, lag1 = 0;
};

// Sample mean, unbiased variance and lag-1 autocorrelation.
Moments moments(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  Moments m;
  for (double value : x) m.mean += value;
  m.mean /= n;
  double squares = 0, products = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    squares += (x[i] - m.mean) * (x[i] - m.mean);
    if (i > 0) products += (x[i] - m.mean) * (x[i - 1] - m.mean);
  }
  m.variance = squares / (n - 1);
  m.lag1 = products / squares;
  return m;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const Moments ma = moments(a), mb = moments(b);
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - ma.mean) * (b[i] - mb.mean);
  return s / (static_cast<double>(a.size()) - 1) / std::sqrt(ma.variance * mb.variance);
}

constexpr int kSamples = 200000;
constexpr double kZ99 = 2.576;  // the two-sided 99 % quantile of N(0, 1)

// The sample's mean, variance and lag-1 correlation against those of independent draws of
// a distribution with this mean, variance and fourth central moment, each within its 99 %
// bound: mean +- z sigma/sqrt(n), variance +- z sqrt((mu4 - sigma^4)/n), lag-1 +- z/sqrt(n).
void check_moments(const std::vector<double>& x, double mean, double variance, double mu4) {
  const double n = static_cast<double>(x.size());
  const Moments m = moments(x);
  const double mean_bound = kZ99 * std::sqrt(variance / n);
  const double variance_bound = kZ99 * std::sqrt((mu4 - variance * variance) / n);
  const double lag1_bound = kZ99 / std::sqrt(n);
  INFO("mean " << m.mean << " (bound " << mean << " +- " << mean_bound << "), variance "
               << m.variance << " (" << variance << " +- " << variance_bound << "), lag-1 "
               << m.lag1 << " (0 +- " << lag1_bound << ")");
  CHECK(std::abs(m.mean - mean) <= mean_bound);
  CHECK(std::abs(m.variance - variance) <= variance_bound);
  CHECK(std::abs(m.lag1) <= lag1_bound);
  WARN("measured: mean " << m.mean << " vs " << mean << " +- " << mean_bound << ", variance "
                         << m.variance << " vs " << variance << " +- " << variance_bound
                         << ", lag-1 " << m.lag1 << " vs 0 +- " << lag1_bound);
}

// For a Gaussian sample: the fraction within one standard deviation of the mean against
// erf(1/sqrt 2), within its binomial 99 % bound (a wrong transform with the right variance
// fails here).
void check_gaussian_shape(const std::vector<double>& x, double mean, double sigma) {
  const double p = std::erf(1 / std::numbers::sqrt2);
  double inside = 0;
  for (double value : x) inside += std::abs(value - mean) < sigma ? 1 : 0;
  const double n = static_cast<double>(x.size());
  INFO("fraction within 1 sigma " << inside / n << " vs " << p);
  CHECK(std::abs(inside / n - p) <= kZ99 * std::sqrt(p * (1 - p) / n));
}

std::string error_of(const std::string& body) {
  return compile_error(diagram(body));
}

const char* kPrefix = "test.xml:3: error: block 'n' (";

}  // namespace

// --- The generator -------------------------------------------------------------------------

TEST_CASE("noise: Philox4x32-10 gives Random123's known answers", "[noise][blocks]") {
  using Words = std::array<std::uint32_t, 4>;
  // github.com/DEShawResearch/random123, tests/kat_vectors: counter, key, result.
  CHECK(blocks::noise::philox4x32_10({0, 0, 0, 0}, {0, 0}) ==
        Words{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8});
  CHECK(blocks::noise::philox4x32_10({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff},
                                     {0xffffffff, 0xffffffff}) ==
        Words{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd});
  CHECK(blocks::noise::philox4x32_10({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344},
                                     {0xa4093822, 0x299f31d0}) ==
        Words{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1});
}

TEST_CASE("noise: the hand-written log and cosine agree with the C library's", "[noise][blocks]") {
  using blocks::noise::cos_2pi;
  using blocks::noise::log_unit;
  CHECK(log_unit(1) == 0);
  CHECK(log_unit(0.5) == -std::numbers::ln2);
  CHECK(cos_2pi(0) == 1);
  CHECK(cos_2pi(0.5) == -1);
  CHECK(cos_2pi(0.25) == 0);
  double worst_log = 0, worst_cos = 0;
  for (int i = 0; i <= 100000; ++i) {
    // u over [2^-53, 1] on a logarithmic grid, and [0, 1) evenly
    const double x = std::exp2(-53.0 * i / 100000);
    const double exact = static_cast<double>(std::log(static_cast<long double>(x)));
    const double ulp = std::nextafter(std::abs(exact), 1e300) - std::abs(exact);
    if (exact != 0) worst_log = std::max(worst_log, std::abs(log_unit(x) - exact) / ulp);
    const double u = i / 100001.0;
    const long double angle = 2 * std::numbers::pi_v<long double> * u;
    worst_cos = std::max(worst_cos, std::abs(cos_2pi(u) - static_cast<double>(std::cos(angle))));
  }
  INFO("log within " << worst_log << " ulp, cos within " << worst_cos);
  CHECK(worst_log <= 2);
  CHECK(worst_cos <= 4e-16);
}

TEST_CASE("noise: samples are Box-Muller and 53-bit uniforms of Philox's words",
          "[noise][blocks]") {
  // The counter is (k low, k high, element, stream), the key (seed, 0); checked here with
  // the C library's log and cos, so within rounding.
  for (std::uint64_t k : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{1} << 33}) {
    const auto g = blocks::noise::philox4x32_10(
        {static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k >> 32), 3, 0}, {42, 0});
    const double u1 = static_cast<double>(((std::uint64_t{g[0]} << 32 | g[1]) >> 11) + 1) / 0x1p53;
    const double u2 = static_cast<double>((std::uint64_t{g[2]} << 32 | g[3]) >> 11) / 0x1p53;
    const double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
    CHECK(blocks::noise::gaussian(42, 3, k) == Approx(z).epsilon(1e-14).margin(1e-15));
    const auto w = blocks::noise::philox4x32_10(
        {static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k >> 32), 3, 1}, {42, 0});
    CHECK(blocks::noise::uniform(42, 3, k) ==
          static_cast<double>((std::uint64_t{w[0]} << 32 | w[1]) >> 11) / 0x1p53);
  }
}

// --- Ports, holding, errors ----------------------------------------------------------------

TEST_CASE("noise: ports, widths and the discrete counter", "[noise][blocks]") {
  RandomNumber n(v({0, 1, 2}), v({1}), v({0}), every(0.1));
  UniformRandomNumber u(v({-1}), v({1}), v({1, 2}), every(0.1));
  BandLimitedWhiteNoise w(v({0.1}), every(0.01), v({23341}));
  for (Block* b : std::initializer_list<Block*>{&n, &u, &w}) {
    CHECK(b->inputs().empty());
    REQUIRE(b->outputs().size() == 1);
    CHECK(b->outputs()[0].name == "y");
    CHECK(b->outputs()[0].depends_on.on_direct_inputs() == false);
    CHECK(b->sample_time().is_discrete());
  }
  CHECK(n.outputs()[0].width == 3);
  CHECK(u.outputs()[0].width == 2);
  CHECK(w.outputs()[0].width == 1);
  CHECK(w.sample_time().period() == 0.01);

  BlockHarness h(n, {});
  REQUIRE(h.discrete_state.size() == 1);
  h.initialize();
  CHECK(h.discrete_state[0] == 0);
  h.output();
  const double first = h.value(0, 1);
  h.output();  // again at the same hit: the same sample
  CHECK(h.value(0, 1) == first);
  h.update();
  CHECK(h.discrete_state[0] == 1);
  h.output();
  CHECK(h.value(0, 1) != first);
  // Element i is mean(i) + sqrt(variance) * gaussian(seed, i, k).
  CHECK(h.value(0, 2) == 2 + blocks::noise::gaussian(0, 2, 1));
}

TEST_CASE("noise: a sample is held between hits and the engine's hit k draws sample k",
          "[noise][blocks]") {
  const Table t = run_text(diagram(R"(<block type="RandomNumber" name="n" mean="1" variance="4"
      seed="5" sample_time="0.1"/>
    <block type="UniformRandomNumber" name="u" seed="5" sample_time="0.1, 0.05"/>
    <block type="BandLimitedWhiteNoise" name="w" power="0.02" sample_time="0.1"/>
    <block type="Clock" name="t"/><log signal="t" name="t"/>
    <log signal="n" name="n"/><log signal="u" name="u"/><log signal="w" name="w"/>)",
                                   R"(<simulation stop="1" solver="rk4" step="0.01"/>)"));
  const std::vector<double> time = t.times(), n = t.column("n"), u = t.column("u"),
                            w = t.column("w");
  REQUIRE(time.size() == 101);
  for (std::size_t i = 0; i < time.size(); ++i) {
    INFO("t = " << time[i]);
    const auto k = static_cast<std::uint64_t>(std::floor(time[i] / 0.1 + 1e-9));
    CHECK(n[i] == 1 + 2 * blocks::noise::gaussian(5, 0, k));
    CHECK(w[i] == std::sqrt(0.02 / 0.1) * blocks::noise::gaussian(23341, 0, k));
    if (time[i] >= 0.05 - 1e-12) {
      const auto j = static_cast<std::uint64_t>(std::floor((time[i] - 0.05) / 0.1 + 1e-9));
      CHECK(u[i] == -1 + 2 * blocks::noise::uniform(5, 0, j));
    } else {
      CHECK(u[i] == 0);  // before its first hit, as every discrete block's output
    }
  }
  // Different at each hit (the Clock makes the steps of 0.01 s; a model of discrete
  // blocks alone steps from hit to hit).
  for (std::size_t i = 10; i < time.size(); i += 10) CHECK(n[i] != n[i - 10]);
}

TEST_CASE("noise: parameter errors", "[noise][blocks][errors]") {
  const auto rn = [](const std::string& attributes) {
    return error_of(R"(<block type="RandomNumber" name="n" )" + attributes + "/>");
  };
  const std::string rn_prefix = std::string(kPrefix) + "RandomNumber): ";
  CHECK(rn(R"(seed="1.5" sample_time="0.1")") ==
        rn_prefix + "seed must be a whole number from 0 to 4294967295, not 1.5");
  CHECK(rn(R"(seed="-1" sample_time="0.1")") ==
        rn_prefix + "seed must be a whole number from 0 to 4294967295, not -1");
  CHECK(rn(R"(seed="4294967296" sample_time="0.1")") ==
        rn_prefix + "seed must be a whole number from 0 to 4294967295, not 4294967296");
  CHECK(rn(R"(seed="1, 2.5" sample_time="0.1")") ==
        rn_prefix + "seed must be a whole number from 0 to 4294967295, not 2.5");
  CHECK(rn(R"(variance="-1" sample_time="0.1")") ==
        rn_prefix + "variance must be finite and >= 0, not -1");
  // Non-finite numbers the engine refuses before the block sees them; built directly, the
  // block refuses them itself.
  CHECK(rn(R"(mean="1/0" sample_time="0.1")") ==
        "test.xml:3: error: block 'n' (RandomNumber), parameter 'mean': '1/0' is not a finite "
        "number");
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(RandomNumber(v({inf}), v({1}), v({0}), every(0.1)),
                    "mean must be finite, not inf");
  CHECK_THROWS_WITH(RandomNumber(v({0}), v({inf}), v({0}), every(0.1)),
                    "variance must be finite and >= 0, not inf");
  CHECK_THROWS_WITH(UniformRandomNumber(v({0}), v({std::nan("")}), v({0}), every(0.1)),
                    "maximum must be finite, not nan");
  CHECK_THROWS_WITH(BandLimitedWhiteNoise(v({inf}), every(0.1), v({0})),
                    "power must be finite and >= 0, not inf");
  CHECK_THROWS_WITH(RandomNumber(v({0}), v({1}), v({inf}), every(0.1)),
                    "seed must be a whole number from 0 to 4294967295, not inf");
  CHECK(rn(R"(mean="1, 2" variance="1, 2, 3" sample_time="0.1")") ==
        rn_prefix +
            "mean, variance and seed: parameters have lengths 2 and 3; use one length, or "
            "scalars");
  CHECK(rn(R"(sample_time="0")") ==
        rn_prefix + "sample_time must be a positive period, or PERIOD, OFFSET");
  CHECK(rn("") ==
        "test.xml:3: error: block 'n' (RandomNumber) needs the parameter "
        "'sample_time' (period [s], or PERIOD, OFFSET: a new sample at each hit)");

  const auto un = [](const std::string& attributes) {
    return error_of(R"(<block type="UniformRandomNumber" name="n" )" + attributes + "/>");
  };
  const std::string un_prefix = std::string(kPrefix) + "UniformRandomNumber): ";
  CHECK(un(R"(minimum="2" maximum="1" sample_time="0.1")") ==
        un_prefix + "minimum must be <= maximum, not 2 > 1");
  CHECK(un(R"(minimum="0, 3" maximum="1, 2" sample_time="0.1")") ==
        un_prefix + "minimum must be <= maximum, not 3 > 2");
  CHECK(un(R"(minimum="-1e308" maximum="1e308" sample_time="0.1")") ==
        un_prefix + "maximum - minimum overflows: 1e+308 - -1e+308");
  CHECK(un(R"(seed="0.5" sample_time="0.1")") ==
        un_prefix + "seed must be a whole number from 0 to 4294967295, not 0.5");

  const auto bl = [](const std::string& attributes) {
    return error_of(R"(<block type="BandLimitedWhiteNoise" name="n" )" + attributes + "/>");
  };
  const std::string bl_prefix = std::string(kPrefix) + "BandLimitedWhiteNoise): ";
  CHECK(bl(R"(power="-0.1" sample_time="0.1")") ==
        bl_prefix + "power must be finite and >= 0, not -0.1");
  CHECK(bl(R"(power="1, 2" seed="1, 2, 3" sample_time="0.1")") ==
        bl_prefix + "power and seed: parameters have lengths 2 and 3; use one length, or scalars");
  CHECK(bl(R"(seed="1e10" sample_time="0.1")") ==
        bl_prefix + "seed must be a whole number from 0 to 4294967295, not 1e+10");
  CHECK(bl(R"(sample_time="-0.1")") ==
        bl_prefix + "sample_time must be a positive period, or PERIOD, OFFSET");

  // The edges of what is allowed build.
  CHECK(rn(R"(variance="0" seed="4294967295" sample_time="0.1")").empty());
  CHECK(un(R"(minimum="1" maximum="1" sample_time="0.1")").empty());
  CHECK(bl(R"(power="0" sample_time="0.1")").empty());
}

// --- Known answers and reproducibility -------------------------------------------------------

TEST_CASE("noise: the first samples of seed 0 are pinned to the bit", "[noise][blocks]") {
  // Seed 0 (BandLimitedWhiteNoise: its default, 23341), element 0, samples 0 to 3, printed
  // with 17 digits from this implementation. A change to the generator, the transforms,
  // the counter layout or the compiler's floating point changes them.
  RandomNumber n(v({0}), v({1}), v({0}), every(0.1));
  CHECK(draw(n, 4) == std::vector<double>{-0.12151797595308181, -0.08187420991589162,
                                          1.7764243331520422, -0.5473441426110118});
  UniformRandomNumber u(v({-1}), v({1}), v({0}), every(0.1));
  CHECK(draw(u, 4) == std::vector<double>{-0.6421370631664383, 0.8228564128822615,
                                          -0.809898920424682, 0.23918875755914737});
  BandLimitedWhiteNoise w(v({0.1}), every(0.1), v({23341}));
  CHECK(draw(w, 4) == std::vector<double>{-0.34718704221963187, 0.009335862758903716,
                                          -0.04316207279698557, 0.26389864398514723});
  // Element 1 of a vector.
  RandomNumber pair(v({0, 0}), v({1}), v({0}), every(0.1));
  CHECK(draw(pair, 2, 1) == std::vector<double>{1.071173269799861, -0.6843032830356064});
}

TEST_CASE("noise: the same seed gives identical runs, another seed other numbers",
          "[noise][blocks]") {
  const auto csv = [](const std::string& seed) {
    return run_text(diagram(R"(<block type="RandomNumber" name="n" mean="0, 1" seed=")" + seed +
                            R"(" sample_time="0.01"/>
    <block type="UniformRandomNumber" name="u" seed=")" +
                            seed +
                            R"(" sample_time="0.02"/>
    <block type="BandLimitedWhiteNoise" name="w" seed=")" +
                            seed +
                            R"(" sample_time="0.01"/>
    <log signal="n" name="n"/><log signal="u" name="u"/><log signal="w" name="w"/>)"))
        .csv;
  };
  const std::string first = csv("7");
  CHECK(first == csv("7"));
  CHECK(first != csv("8"));

  // Same seed, same numbers (Simulink's rule): two blocks, and a seed vector's element 0.
  const Table t =
      run_text(diagram(R"(<block type="RandomNumber" name="a" seed="9" sample_time="0.01"/>
    <block type="RandomNumber" name="b" seed="9" sample_time="0.01"/>
    <block type="RandomNumber" name="c" seed="9, 9" sample_time="0.01"/>
    <block type="RandomNumber" name="d" seed="10" sample_time="0.01"/>
    <log signal="a" name="a"/><log signal="b" name="b"/><log signal="c" name="c"/>
    <log signal="d" name="d"/>)"));
  CHECK(t.column("a") == t.column("b"));
  CHECK(t.column("a") == t.column("c[0]"));
  CHECK(t.column("c[0]") != t.column("c[1]"));  // each element its own stream
  CHECK(t.column("a") != t.column("d"));
}

// --- Statistics ------------------------------------------------------------------------------

TEST_CASE("noise: RandomNumber's moments within their 99 % bounds", "[noise][blocks][stats]") {
  // Mean 1.5, variance 4: mu4 = 3 sigma^4.
  RandomNumber n(v({1.5}), v({4}), v({0}), every(0.1));
  const std::vector<double> x = draw(n, kSamples);
  check_moments(x, 1.5, 4, 3 * 16);
  check_gaussian_shape(x, 1.5, 2);

  // Two elements of one block, and two seeds, uncorrelated.
  RandomNumber pair(v({0}), v({1}), v({3}), every(0.1));
  RandomNumber other(v({0}), v({1}), v({4}), every(0.1));
  RandomNumber vector(v({0, 0}), v({1}), v({3}), every(0.1));
  const std::vector<double> a = draw(pair, kSamples), b = draw(other, kSamples),
                            e0 = draw(vector, kSamples, 0), e1 = draw(vector, kSamples, 1);
  const double bound = kZ99 / std::sqrt(static_cast<double>(kSamples));
  INFO("seeds 3 and 4: " << correlation(a, b) << ", elements 0 and 1: " << correlation(e0, e1)
                         << ", bound " << bound);
  CHECK(std::abs(correlation(a, b)) <= bound);
  CHECK(std::abs(correlation(e0, e1)) <= bound);
  CHECK(a == e0);
}

TEST_CASE("noise: UniformRandomNumber's moments within their 99 % bounds",
          "[noise][blocks][stats]") {
  // On [-2, 3]: mean 1/2, variance (b - a)^2/12, mu4 = (b - a)^4/80.
  UniformRandomNumber u(v({-2}), v({3}), v({0}), every(0.1));
  const std::vector<double> x = draw(u, kSamples);
  check_moments(x, 0.5, 25.0 / 12, 625.0 / 80);
  for (double value : x) {
    if (value < -2 || value > 3) FAIL("sample " << value << " outside [-2, 3]");
  }
  // The uniform stream is not the Gaussian one of the same seed.
  RandomNumber n(v({0}), v({1}), v({0}), every(0.1));
  CHECK(std::abs(correlation(x, draw(n, kSamples))) <=
        kZ99 / std::sqrt(static_cast<double>(kSamples)));
}

TEST_CASE("noise: BandLimitedWhiteNoise's variance is power/sample_time",
          "[noise][blocks][stats]") {
  // power 0.02 at 10 ms: variance 2.
  BandLimitedWhiteNoise w(v({0.02}), every(0.01), v({23341}));
  const std::vector<double> x = draw(w, kSamples);
  check_moments(x, 0, 2, 3 * 4);
  check_gaussian_shape(x, 0, std::sqrt(2.0));
}
