#include "bikesim/sim/encoders.hpp"

#include <algorithm>
#include <cmath>

namespace bikesim::sim {

SteerEncoder::SteerEncoder(std::int64_t counts_per_rev)
    : resolution_rad_(2.0 * kPi / static_cast<double>(std::max<std::int64_t>(counts_per_rev, 1))) {}

std::int64_t SteerEncoder::counts(double angle_rad) const {
  if (!std::isfinite(angle_rad)) return 0;
  return static_cast<std::int64_t>(std::floor(angle_rad / resolution_rad_));
}

FoawEstimator::FoawEstimator(int window_samples, double error_bound)
    : capacity_(static_cast<std::size_t>(std::clamp(window_samples, 2, static_cast<int>(kMaxFoawWindow)))),
      error_bound_(error_bound) {}

void FoawEstimator::reset() {
  buffer_.fill(0.0);
  newest_ = size_ = 0;
  velocity_ = 0.0;
  last_window_ = 0;
}

double FoawEstimator::at(std::size_t age) const { return buffer_[(newest_ + capacity_ - age) % capacity_]; }

double FoawEstimator::update(double position, double period_s) {
  newest_ = (newest_ + 1) % capacity_;
  buffer_[newest_] = position;
  size_ = std::min(size_ + 1, capacity_);
  if (size_ < 2 || !(period_s > 0.0)) {
    velocity_ = 0.0;
    last_window_ = 0;
    return velocity_;
  }
  const double y0 = at(0);
  double best = (y0 - at(1)) / period_s;
  int best_n = 1;
  for (std::size_t n = 2; n < size_; ++n) {
    const double slope = (y0 - at(n)) / (static_cast<double>(n) * period_s);
    bool fits = true;
    for (std::size_t j = 1; j < n && fits; ++j) {
      const double on_line = y0 - slope * static_cast<double>(j) * period_s;
      fits = std::abs(at(j) - on_line) <= error_bound_;
    }
    if (!fits) break;
    best = slope;
    best_n = static_cast<int>(n);
  }
  velocity_ = best;
  last_window_ = best_n;
  return velocity_;
}

RearWheelEncoder::RearWheelEncoder(const RearWheelEncoderConfig& cfg)
    : cfg_(cfg),
      resolution_rad_(2.0 * kPi / static_cast<double>(std::max<std::int64_t>(cfg.counts_per_rev, 1))),
      foaw_(cfg.foaw_window_samples, cfg.foaw_error_counts) {}

void RearWheelEncoder::reset() {
  foaw_.reset();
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
  speed_mps_ = counts_per_s * resolution_rad_ * cfg_.wheel_radius_m;
}

}  // namespace bikesim::sim
