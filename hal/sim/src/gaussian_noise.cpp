#include "bikesim/sim/gaussian_noise.hpp"

#include <array>
#include <cmath>

namespace bikesim::sim {
namespace {

std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31U);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
// The top 53 bits of a draw as a double in [0, 1).
double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11U) * 0x1.0p-53; }

// The 128-layer ziggurat of the standard normal density f(x) = exp(-x^2/2) (Marsaglia & Tsang 2000, Doornik
// 2005): layer i spans [0, x[i]] at height f(x[i]); every layer, and the base strip with the tail beyond r,
// has area v.
constexpr int kLayers = 128;
constexpr double kTailStart = 3.442619855899;       // r: where the tail begins
constexpr double kLayerArea = 9.91256303526217e-3;  // v
struct Ziggurat {
  std::array<double, kLayers + 1> x{};
  std::array<double, kLayers> ratio{};  // x[i+1] / x[i]: |u| below it is inside layer i's rectangle for sure
};
Ziggurat make_ziggurat() {
  Ziggurat z;
  double f = std::exp(-0.5 * kTailStart * kTailStart);
  z.x[0] = kLayerArea / f;  // the base strip as a rectangle of the same area
  z.x[1] = kTailStart;
  z.x[kLayers] = 0.0;
  for (int i = 2; i < kLayers; ++i) {
    z.x[i] = std::sqrt(-2.0 * std::log(kLayerArea / z.x[i - 1] + f));
    f = std::exp(-0.5 * z.x[i] * z.x[i]);
  }
  for (int i = 0; i < kLayers; ++i) z.ratio[i] = z.x[i + 1] / z.x[i];
  return z;
}
// Built before main(): the RT thread only reads it.
const Ziggurat kZiggurat = make_ziggurat();

}  // namespace

void GaussianNoise::reseed(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& s : s_) s = splitmix64(x);
}

std::uint64_t GaussianNoise::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17U;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double GaussianNoise::uniform() { return unit_interval(next()); }

// Beyond r (Marsaglia 1964, as in Marsaglia & Tsang 2000): exact, and needed in about 1 of 3500 samples.
double GaussianNoise::tail(bool negative) {
  double x = 0.0;
  double y = 0.0;
  do {
    x = std::log(1.0 - uniform()) / kTailStart;  // 1 - u is in (0, 1]: log never sees 0
    y = std::log(1.0 - uniform());
  } while (-2.0 * y < x * x);
  return negative ? x - kTailStart : kTailStart - x;
}

double GaussianNoise::standard_normal() {
  const Ziggurat& z = kZiggurat;
  for (;;) {
    const std::uint64_t bits = next();
    const auto layer = static_cast<int>(bits & (kLayers - 1));  // the low 7 bits; the uniform uses the top 53
    const double u = 2.0 * unit_interval(bits) - 1.0;           // [-1, 1)
    if (std::abs(u) < z.ratio[layer]) return u * z.x[layer];    // inside the rectangle under the curve
    if (layer == 0) return tail(u < 0.0);
    // The wedge between the rectangle and the curve: accept under f.
    const double x = u * z.x[layer];
    const double f_outer = std::exp(-0.5 * (z.x[layer] * z.x[layer] - x * x));
    const double f_inner = std::exp(-0.5 * (z.x[layer + 1] * z.x[layer + 1] - x * x));
    if (f_inner + uniform() * (f_outer - f_inner) < 1.0) return x;
  }
}

double GaussianNoise::sample(double std_dev) {
  if (std_dev == 0.0) return 0.0;
  return standard_normal() * std_dev;
}

}  // namespace bikesim::sim
