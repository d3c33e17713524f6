#include "bikesim/sim/torque_sensor.hpp"

#include <algorithm>
#include <cmath>

namespace bikesim::sim {

TorqueSensor::TorqueSensor(const TorqueSensorConfig& cfg, std::uint64_t seed)
    : cfg_(cfg),
      noise_(seed),
      lsb_(cfg.full_scale_Nm / std::ldexp(1.0, cfg.adc_bits - 1)),
      counts_per_Nm_(1.0 / lsb_),
      max_counts_(static_cast<int>(std::ldexp(1.0, cfg.adc_bits)) - 1) {
  cfg_.average_samples = std::clamp(cfg_.average_samples, 1, static_cast<int>(kMaxTorqueAverageSamples));
  reset(seed);
}

void TorqueSensor::reset(std::uint64_t seed) {
  noise_.reseed(seed);
  window_.fill(0);
  rail_.fill(false);
  next_ = filled_ = 0;
  sum_counts_ = 0;
  saturated_in_window_ = 0;
  last_counts_ = cfg_.adc_zero_counts;
}

void TorqueSensor::sample(double true_torque_Nm) {
  const double measured =
      cfg_.sign * true_torque_Nm + cfg_.torque_offset_Nm + noise_.sample(cfg_.torque_noise_std_Nm);
  double counts_real = std::nearbyint(measured * counts_per_Nm_) + cfg_.adc_zero_counts;
  if (!std::isfinite(counts_real))
    counts_real = measured > 0.0 ? max_counts_ : 0.0;  // NaN maps to the low rail
  const int counts = static_cast<int>(std::clamp(counts_real, 0.0, static_cast<double>(max_counts_)));
  const bool rail = counts == 0 || counts == max_counts_;
  const auto n = static_cast<std::size_t>(cfg_.average_samples);
  if (filled_ == n) {  // drop the oldest
    sum_counts_ -= window_[next_];
    saturated_in_window_ -= rail_[next_] ? 1 : 0;
  } else {
    ++filled_;
  }
  window_[next_] = counts - cfg_.adc_zero_counts;
  rail_[next_] = rail;
  sum_counts_ += window_[next_];
  saturated_in_window_ += rail ? 1 : 0;
  next_ = next_ + 1 == n ? 0 : next_ + 1;  // next_ < n: the wrap without an integer division
  last_counts_ = counts;
}

double TorqueSensor::reading_Nm() const {
  if (filled_ == 0) return 0.0;
  return static_cast<double>(sum_counts_) * lsb_ / static_cast<double>(filled_);
}

}  // namespace bikesim::sim
