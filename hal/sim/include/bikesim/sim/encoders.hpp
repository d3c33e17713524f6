#pragma once
// Quantized encoders: the steer encoder (152000 counts/rev) and the rear-wheel encoder (1152 counts/rev,
// rig-facts.md) with its speed estimator. Counts are floor(angle / resolution), as an incremental encoder
// counting edges from its index at angle 0.
#include <array>
#include <cstdint>

#include "bikesim/core/foaw_estimator.hpp"
#include "bikesim/core/moving_average.hpp"
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

class SteerEncoder {
 public:
  explicit SteerEncoder(std::int64_t counts_per_rev = 152000);
  [[nodiscard]] std::int64_t counts(double angle_rad) const;
  [[nodiscard]] double angle_rad(std::int64_t counts) const {
    return static_cast<double>(counts) * resolution_rad_;
  }
  [[nodiscard]] double quantize(double angle) const { return angle_rad(counts(angle)); }
  [[nodiscard]] double resolution_rad() const { return resolution_rad_; }

 private:
  double resolution_rad_;
};

class RearWheelEncoder {
 public:
  explicit RearWheelEncoder(const RearWheelEncoderConfig& cfg);
  void reset();
  // Samples the wheel angle (once per loop period) and updates the speed estimate.
  void sample(double wheel_angle_rad, double period_s);

  [[nodiscard]] std::int64_t counts() const { return counts_; }
  [[nodiscard]] double angle_rad() const { return static_cast<double>(counts_) * resolution_rad_; }
  [[nodiscard]] double speed_mps() const { return speed_mps_; }
  [[nodiscard]] double resolution_rad() const { return resolution_rad_; }
  [[nodiscard]] const core::FoawEstimator& foaw() const { return foaw_; }

 private:
  RearWheelEncoderConfig cfg_;
  double resolution_rad_;
  core::FoawEstimator foaw_;
  core::MovingAverage average_;
  std::int64_t counts_ = 0;
  std::int64_t previous_counts_ = 0;
  bool has_previous_ = false;
  double speed_mps_ = 0.0;
};

}  // namespace bikesim::sim
