#pragma once
// Seeded Gaussian noise with a fixed-size state and a portable algorithm (the standard library's distributions are
// implementation-defined): xoshiro256** (Blackman & Vigna 2018) seeded by splitmix64, Box-Muller transform.
#include <cstdint>

namespace bikesim::sim {

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed);
  // One N(0, std^2) sample.
  double sample(double std_dev);
  // A uniform double in [0, 1).
  double uniform();

 private:
  std::uint64_t next();
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace bikesim::sim
