#include "bikesim/core/foaw_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bikesim::core {

namespace {
// 1/k for every window length k (correctly rounded: constexpr division is IEEE division).
constexpr std::array<double, kMaxFoawWindow + 1> kReciprocal = [] {
  std::array<double, kMaxFoawWindow + 1> r{};
  for (std::size_t k = 1; k <= kMaxFoawWindow; ++k) r[k] = 1.0 / static_cast<double>(k);
  return r;
}();
}  // namespace

FoawEstimator::FoawEstimator(int window_samples, double error_bound, bool best_fit)
    : best_fit_(best_fit),
      capacity_(static_cast<std::size_t>(std::clamp(window_samples, 2, static_cast<int>(kMaxFoawWindow)))),
      error_bound_(error_bound) {}

void FoawEstimator::reset() {
  buffer_.fill(0.0);
  newest_ = size_ = 0;
  velocity_ = 0.0;
  last_window_ = 0;
}

// The buffer is mirrored (sample i at i and i + capacity), so the window is contiguous backwards from newest
// + capacity.
double FoawEstimator::at(std::size_t age) const { return buffer_[newest_ + capacity_ - age]; }

double FoawEstimator::update(double position, double period_s) {
  newest_ = newest_ + 1 == capacity_ ? 0 : newest_ + 1;
  buffer_[newest_] = position;
  buffer_[newest_ + capacity_] = position;
  size_ = std::min(size_ + 1, capacity_);
  if (size_ < 2 || !(period_s > 0.0)) {
    velocity_ = 0.0;
    last_window_ = 0;
    return velocity_;
  }
  // Newest first, contiguous in the mirrored buffer.
  const double* newest = &buffer_[newest_ + capacity_];
  velocity_ = best_fit_ ? best_fit(newest, period_s) : end_fit(newest, period_s);
  return velocity_;
}

double FoawEstimator::end_fit(const double* newest, double period_s) {
  const auto y = [newest](std::size_t age) { return *(newest - age); };
  const double y0 = y(0);
  double best_slope_per_sample = y0 - y(1);
  int best_n = 1;
  // Window n fits when its slope per sample s_n = (y0 - y_n)/n satisfies |y_j - (y0 - s_n j)| <= d for all 0
  // < j < n, i.e. s_n lies in every interval [(y0 - y_j - d)/j, (y0 - y_j + d)/j]: keep their running
  // intersection, O(N). The quotients multiply by 1/j from a table: three divisions per window were a sixth
  // of a simulated cycle (README, throughput).
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (std::size_t n = 2; n < size_; ++n) {
    const double a = y0 - y(n - 1);
    lo = std::max(lo, (a - error_bound_) * kReciprocal[n - 1]);
    hi = std::min(hi, (a + error_bound_) * kReciprocal[n - 1]);
    const double slope_per_sample = (y0 - y(n)) * kReciprocal[n];
    if (!(slope_per_sample >= lo && slope_per_sample <= hi)) break;
    best_slope_per_sample = slope_per_sample;
    best_n = static_cast<int>(n);
  }
  last_window_ = best_n;
  return best_slope_per_sample / period_s;
}

double FoawEstimator::best_fit(const double* newest, double period_s) {
  const auto y = [newest](std::size_t age) { return *(newest - age); };
  double best = (y(0) - y(1)) / period_s;
  int best_n = 1;
  // Running sums over ages j = 0..n of j, j^2, y_j, j y_j give the least-squares line y_j = a - s j in O(1)
  // per n; the check against all n + 1 samples makes the whole estimate O(N^2) (N <= 64).
  double sj = 1.0, sjj = 1.0, sy = y(0) + y(1), sjy = y(1);
  for (std::size_t n = 2; n < size_; ++n) {
    const auto jn = static_cast<double>(n);
    sj += jn;
    sjj += jn * jn;
    sy += y(n);
    sjy += jn * y(n);
    const double m = jn + 1.0;
    const double slope = -(sjy - sj * sy / m) / (sjj - sj * sj / m);  // per sample, positive forward in time
    const double intercept = (sy + slope * sj) / m;
    bool fits = true;
    for (std::size_t j = 0; j <= n && fits; ++j)
      fits = std::abs(y(j) - (intercept - slope * static_cast<double>(j))) <= error_bound_;
    if (!fits) break;
    best = slope / period_s;
    best_n = static_cast<int>(n);
  }
  last_window_ = best_n;
  return best;
}

}  // namespace bikesim::core
