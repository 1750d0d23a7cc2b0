// Random sources: discrete blocks (at a `sample_time`) that draw a new sample at each hit
// and hold it until the next one.
//   RandomNumber           y = mean + sqrt(variance) * N(0, 1)            (Gaussian)
//   UniformRandomNumber    y = minimum + (maximum - minimum) * U[0, 1)
//   BandLimitedWhiteNoise  y = sqrt(power / period) * N(0, 1): white noise of power
//                          spectral density `power` sampled at `sample_time`
//
// Reproducible to the bit on every platform and compiler, and for any --jobs of a sweep:
// the k-th sample (k = 0 at the block's first hit) of output element i is a pure function
// of (seed(i), i, k), computed by a counter-based generator written down here (Philox4x32-10,
// Salmon et al., SC'11, checked against Random123's known-answer vectors) and Box-Muller
// with a logarithm and cosine written here too: nothing comes from <random>, whose
// distributions are implementation-defined, or from the C library's log/cos, which are not
// correctly rounded and differ between libraries. noise.cpp is compiled without
// floating-point contraction (FMA), so every operation is one IEEE-754 rounding.
//
// Seeds, as Simulink's: a seed is a whole number from 0 to 2^32 - 1; the same seed gives the
// same numbers (two RandomNumber blocks with seed 7 give the same sequence, and a
// BandLimitedWhiteNoise with seed 7 that sequence's standard normals scaled); defaults are
// Simulink's (0, and 23341 for BandLimitedWhiteNoise). Give each block its own seed for
// independent noises. The elements of a vector output are independent streams, whether the
// seed is one number or one per element. UniformRandomNumber draws from a stream of its own,
// unrelated to the Gaussian blocks' with the same seed.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "blockflow/registry.h"

namespace blockflow::blocks {

namespace noise {

// Philox4x32-10: 10 rounds of the Philox bijection of a 128-bit counter under a 64-bit key.
std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> counter,
                                           std::array<std::uint32_t, 2> key);

// Which distribution a stream feeds; part of the counter, so that the streams differ.
enum class Stream : std::uint32_t { kGaussian = 0, kUniform = 1 };

// Sample k of element `element` for `seed`: the counter is (k's low and high words,
// element, stream), the key (seed, 0).
double uniform(std::uint32_t seed, std::uint32_t element, std::uint64_t k);   // in [0, 1)
double gaussian(std::uint32_t seed, std::uint32_t element, std::uint64_t k);  // N(0, 1)

// What gaussian() uses instead of std::log and std::cos: only +, -, *, / and frexp/floor,
// each exact or correctly rounded, so the same on every platform (within 2 ulp of the
// true value).
double log_unit(double x);  // ln x for x in (0, 1]
double cos_2pi(double u);   // cos(2*pi*u) for u in [0, 1)

}  // namespace noise

// y(i) = min(offset(i) + scale(i) * draw(seed(i), i, k), upper(i)) at hit k, held between
// hits (`upper` keeps a uniform sample's rounding from passing its maximum).
class RandomSource : public Block {
 public:
  void configure(Configuration& config) override { config.set_discrete_state_size(1); }
  void initialize(InitialContext& c) const override { c.discrete_state()[0] = 0; }
  void output(Context& c) const override;
  // The next hit draws the next sample.
  void update(Context& c) const override { c.discrete_state()[0] += 1; }

 protected:
  // Checked and expanded to the output's width, each vector one value per element.
  struct Elements {
    Eigen::VectorXd offset, scale, upper;
    std::vector<std::uint32_t> seed;
  };
  // The seeds of `width` elements from one seed or one per element (BlockError unless whole
  // numbers from 0 to 2^32 - 1).
  static std::vector<std::uint32_t> seeds(const Eigen::VectorXd& seed, int width);
  RandomSource(noise::Stream stream, SampleTime sample_time, Elements elements);

 private:
  noise::Stream stream_;
  Elements e_;
};

class RandomNumber final : public RandomSource {
 public:
  // <block type="RandomNumber" name="n" mean="0" variance="0.01" seed="1" sample_time="1e-3"/>
  RandomNumber(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance,
               const Eigen::VectorXd& seed, SampleTime sample_time);
};

class UniformRandomNumber final : public RandomSource {
 public:
  // <block type="UniformRandomNumber" name="u" minimum="-1" maximum="1" sample_time="0.1"/>
  UniformRandomNumber(const Eigen::VectorXd& minimum, const Eigen::VectorXd& maximum,
                      const Eigen::VectorXd& seed, SampleTime sample_time);
};

class BandLimitedWhiteNoise final : public RandomSource {
 public:
  // <block type="BandLimitedWhiteNoise" name="w" power="1e-4" sample_time="1e-3"/>
  BandLimitedWhiteNoise(const Eigen::VectorXd& power, SampleTime sample_time,
                        const Eigen::VectorXd& seed);
};

void register_noise_blocks(BlockRegistry& registry);

}  // namespace blockflow::blocks
