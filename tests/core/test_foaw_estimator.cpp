// core::FoawEstimator (the rear-wheel speed estimator of both rig backends) and core::MovingAverage.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "bikesim/core/foaw_estimator.hpp"
#include "bikesim/core/moving_average.hpp"

using bikesim::core::FoawEstimator;
using bikesim::core::MovingAverage;

TEST_CASE("FOAW: the O(N) implementation equals the textbook O(N^2) end-fit check") {
  // Reference: for n = 1, 2, ... the line through y_0 and y_n must pass within d of every y_j, 0 < j < n.
  const int N = 32;
  const double d = 2.7183;  // not a ratio p/n with n < 64: no exact ties between the two formulations
  FoawEstimator foaw(N, d);
  std::vector<double> history;  // newest last
  std::mt19937_64 gen(3);
  // A uniform double in [0, 1) from the top 53 bits: the same sequence with every standard library.
  const auto uniform = [&gen] { return static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  double pos = 0.0;
  int short_windows = 0, long_windows = 0;
  for (int k = 0; k < 5000; ++k) {
    // Integer steps: a trend that changes, one count of jitter, occasional jumps of 6 counts.
    pos += (k % 700 < 350 ? 2.0 : 5.0) + std::floor(uniform() * 2.0) + (uniform() < 0.03 ? 6.0 : 0.0);
    history.push_back(pos);
    const double v = foaw.update(pos, 1e-3);
    const int size = std::min<int>(N, static_cast<int>(history.size()));
    if (size < 2) continue;
    auto y = [&](int age) { return history[history.size() - 1 - static_cast<std::size_t>(age)]; };
    int best_n = 1;
    for (int n = 2; n < size; ++n) {
      const double slope = (y(0) - y(n)) / n;
      bool fits = true;
      for (int j = 1; j < n; ++j) fits = fits && std::abs(y(j) - (y(0) - slope * j)) <= d;
      if (!fits) break;
      best_n = n;
    }
    REQUIRE(foaw.last_window() == best_n);
    short_windows += best_n < 8 ? 1 : 0;
    long_windows += best_n > 20 ? 1 : 0;
    REQUIRE(v == doctest::Approx((y(0) - y(best_n)) / (best_n * 1e-3)).epsilon(1e-12));
  }
  CHECK(short_windows > 100);  // the data exercise both outcomes of the check
  CHECK(long_windows > 100);
}

TEST_CASE("FOAW: a window longer than kMaxFoawWindow is clamped, the first sample gives no estimate") {
  FoawEstimator foaw(1000, 0.5);
  CHECK(foaw.update(0.0, 1e-3) == 0.0);
  CHECK(foaw.last_window() == 0);
  // A straight line: every window fits, so the window grows by one each sample until the clamp.
  for (int k = 1; k < 200; ++k) foaw.update(2.0 * k, 1e-3);
  CHECK(foaw.last_window() == static_cast<int>(bikesim::core::kMaxFoawWindow) - 1);
  CHECK(foaw.velocity() == doctest::Approx(2000.0));
  foaw.reset();
  CHECK(foaw.velocity() == 0.0);
  CHECK(foaw.update(5.0, 1e-3) == 0.0);
}

TEST_CASE("moving average: the mean of the last n values, pass-through for n = 1, clamped to 1..16") {
  MovingAverage three(3);
  CHECK(three.update(3.0) == 3.0);  // fewer than n values: the mean of those seen
  CHECK(three.update(6.0) == 4.5);
  CHECK(three.update(9.0) == 6.0);
  CHECK(three.update(12.0) == 9.0);  // 3.0 left the window
  three.reset();
  CHECK(three.update(1.0) == 1.0);
  MovingAverage one(1);
  CHECK(one.update(7.0) == 7.0);
  CHECK(one.update(-2.0) == -2.0);
  MovingAverage zero(0);  // clamped to 1
  zero.update(4.0);
  CHECK(zero.update(8.0) == 8.0);
  MovingAverage many(100);  // clamped to 16
  for (int k = 0; k < 16; ++k) many.update(0.0);
  CHECK(many.update(16.0) == doctest::Approx(1.0));
}
