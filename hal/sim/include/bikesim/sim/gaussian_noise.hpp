#pragma once
// Seeded Gaussian noise with a fixed-size state and a portable algorithm (the standard library's
// distributions are implementation-defined): xoshiro256** (Blackman & Vigna 2018) seeded by splitmix64, and
// the ziggurat method of Marsaglia & Tsang (2000, J. Stat. Softw. 5(8)) with 128 layers in the form of
// Doornik (2005, "An improved ziggurat method to generate normal random samples"): the layer index and the
// uniform come from disjoint bits of one draw. About 98.8 % of the samples cost one draw, one table look-up
// and one multiply; Box-Muller needed a log, a sqrt and a sin/cos per two samples, a third of the virtual
// rig's cycle at 10 kHz ADC sampling (README, throughput).
#include <cstdint>

namespace bikesim::sim {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed);
  // One N(0, std^2) sample; std_dev == 0 returns 0 and draws nothing.
  double sample(double std_dev);
  // A uniform double in [0, 1).
  double uniform();

 private:
  std::uint64_t next();
  double standard_normal();
  double tail(bool negative);
  std::uint64_t s_[4]{};
};

}  // namespace bikesim::sim
