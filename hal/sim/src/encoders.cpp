#include "bikesim/sim/encoders.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bikesim::sim {

SteerEncoder::SteerEncoder(std::int64_t counts_per_rev)
    : resolution_rad_(2.0 * kPi / static_cast<double>(std::max<std::int64_t>(counts_per_rev, 1))) {}

std::int64_t SteerEncoder::counts(double angle_rad) const {
  if (!std::isfinite(angle_rad)) return 0;
  return static_cast<std::int64_t>(std::floor(angle_rad / resolution_rad_));
}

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

// The buffer is mirrored (sample i at i and i + capacity), so the window is contiguous backwards from newest + capacity.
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
  double best = (y0 - y(1)) / period_s;
  int best_n = 1;
  // Window n fits when its slope per sample s_n = (y0 - y_n)/n satisfies |y_j - (y0 - s_n j)| <= d for all 0 < j < n,
  // i.e. s_n lies in every interval [(y0 - y_j - d)/j, (y0 - y_j + d)/j]: keep their running intersection, O(N).
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (std::size_t n = 2; n < size_; ++n) {
    const double j = static_cast<double>(n - 1);
    lo = std::max(lo, (y0 - y(n - 1) - error_bound_) / j);
    hi = std::min(hi, (y0 - y(n - 1) + error_bound_) / j);
    const double slope_per_sample = (y0 - y(n)) / static_cast<double>(n);
    if (!(slope_per_sample >= lo && slope_per_sample <= hi)) break;
    best = slope_per_sample / period_s;
    best_n = static_cast<int>(n);
  }
  last_window_ = best_n;
  return best;
}

double FoawEstimator::best_fit(const double* newest, double period_s) {
  const auto y = [newest](std::size_t age) { return *(newest - age); };
  double best = (y(0) - y(1)) / period_s;
  int best_n = 1;
  // Running sums over ages j = 0..n of j, j^2, y_j, j y_j give the least-squares line y_j = a - s j in O(1) per n;
  // the check against all n + 1 samples makes the whole estimate O(N^2) (N <= 64).
  double sj = 1.0, sjj = 1.0, sy = y(0) + y(1), sjy = y(1);
  for (std::size_t n = 2; n < size_; ++n) {
    const double jn = static_cast<double>(n);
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

MovingAverage::MovingAverage(int samples)
    : size_(static_cast<std::size_t>(std::clamp(samples, 1, 16))) {}

void MovingAverage::reset() {
  window_.fill(0.0);
  next_ = filled_ = 0;
  sum_ = 0.0;
}

double MovingAverage::update(double value) {
  if (filled_ == size_) {
    sum_ -= window_[next_];
  } else {
    ++filled_;
  }
  window_[next_] = value;
  sum_ += value;
  next_ = next_ + 1 == size_ ? 0 : next_ + 1;  // next_ < size_: the wrap without an integer division
  return sum_ / static_cast<double>(filled_);
}

RearWheelEncoder::RearWheelEncoder(const RearWheelEncoderConfig& cfg)
    : cfg_(cfg),
      resolution_rad_(2.0 * kPi / static_cast<double>(std::max<std::int64_t>(cfg.counts_per_rev, 1))),
      foaw_(cfg.foaw_window_samples, cfg.foaw_error_counts, cfg.foaw_best_fit),
      average_(cfg.average_samples) {}

void RearWheelEncoder::reset() {
  foaw_.reset();
  average_.reset();
  counts_ = previous_counts_ = 0;
  has_previous_ = false;
  speed_mps_ = 0.0;
}

void RearWheelEncoder::sample(double wheel_angle_rad, double period_s) {
  counts_ = std::isfinite(wheel_angle_rad) ? static_cast<std::int64_t>(std::floor(wheel_angle_rad / resolution_rad_)) : counts_;
  double counts_per_s = 0.0;
  if (cfg_.estimator == RearWheelEncoderConfig::Estimator::kFoaw) {
    counts_per_s = foaw_.update(static_cast<double>(counts_), period_s);
  } else if (has_previous_ && period_s > 0.0) {
    counts_per_s = static_cast<double>(counts_ - previous_counts_) / period_s;
  }
  previous_counts_ = counts_;
  has_previous_ = true;
  speed_mps_ = average_.update(counts_per_s * resolution_rad_ * cfg_.wheel_radius_m);
}

}  // namespace bikesim::sim
