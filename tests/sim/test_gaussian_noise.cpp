// GaussianNoise (the ziggurat): seeded and repeatable, and its samples are standard normal by a
// Kolmogorov-Smirnov test against Phi(x) = erfc(-x / sqrt 2) / 2, with the tail beyond r = 3.4426 as often as
// the normal law says.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bikesim/sim/gaussian_noise.hpp"

using bikesim::sim::GaussianNoise;

namespace {
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
}  // namespace

TEST_CASE("Gaussian noise: one seed gives one sequence, another seed another, std 0 draws nothing") {
  GaussianNoise a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.sample(1.0);
    CHECK(x == b.sample(1.0));
    differs = differs || x != c.sample(1.0);
  }
  CHECK(differs);
  GaussianNoise d(42), e(42);
  CHECK(d.sample(0.0) == 0.0);
  CHECK(d.sample(1.0) == e.sample(1.0));  // the zero-std call consumed no draw
  GaussianNoise f(7), g(7);
  CHECK(f.sample(0.25) == 0.25 * g.sample(1.0));
}

TEST_CASE("Gaussian noise: the samples are N(0, 1) (Kolmogorov-Smirnov at 1 %, moments, the tail beyond r)") {
  const int n = 200000;
  GaussianNoise rng(2026);
  std::vector<double> x(n);
  double sum = 0.0, sum2 = 0.0;
  int beyond_r = 0, beyond_3 = 0;
  for (double& v : x) {
    v = rng.sample(1.0);
    REQUIRE(std::isfinite(v));
    sum += v;
    sum2 += v * v;
    beyond_r += std::abs(v) > 3.442619855899;
    beyond_3 += std::abs(v) > 3.0;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  CHECK(std::abs(mean) < 5.0 / std::sqrt(double(n)));             // 5 standard errors
  CHECK(std::abs(var - 1.0) < 5.0 * std::sqrt(2.0 / double(n)));  // var of the sample variance: 2/n
  std::sort(x.begin(), x.end());
  double d_max = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = normal_cdf(x[static_cast<std::size_t>(i)]);
    d_max = std::max({d_max, cdf - double(i) / n, double(i + 1) / n - cdf});
  }
  CHECK(d_max < 1.63 / std::sqrt(double(n)));  // the 1 % critical value of the KS statistic
  // Both sides of the tail (the samples beyond r come from the tail algorithm, not the layers).
  const double p_r = 2.0 * (1.0 - normal_cdf(3.442619855899));
  const double p_3 = 2.0 * (1.0 - normal_cdf(3.0));
  CHECK(std::abs(beyond_r - n * p_r) < 5.0 * std::sqrt(n * p_r));
  CHECK(std::abs(beyond_3 - n * p_3) < 5.0 * std::sqrt(n * p_3));
  CHECK(x.front() < -3.442619855899);
  CHECK(x.back() > 3.442619855899);
}
