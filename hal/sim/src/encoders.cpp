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
  counts_ = std::isfinite(wheel_angle_rad)
                ? static_cast<std::int64_t>(std::floor(wheel_angle_rad / resolution_rad_))
                : counts_;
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
