#pragma once
// Quantized encoders: the steer encoder (152000 counts/rev) and the rear-wheel encoder (1152 counts/rev, rig-facts.md)
// with its speed estimator. Counts are floor(angle / resolution), as an incremental encoder counting edges from its
// index at angle 0.
#include <array>
#include <cstdint>

#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

class SteerEncoder {
 public:
  explicit SteerEncoder(std::int64_t counts_per_rev = 152000);
  [[nodiscard]] std::int64_t counts(double angle_rad) const;
  [[nodiscard]] double angle_rad(std::int64_t counts) const { return static_cast<double>(counts) * resolution_rad_; }
  [[nodiscard]] double quantize(double angle) const { return angle_rad(counts(angle)); }
  [[nodiscard]] double resolution_rad() const { return resolution_rad_; }

 private:
  double resolution_rad_;
};

// End-fit first-order adaptive window (Janabi-Sharifi, Hayward, Chen, IEEE Trans. Control Syst. Technol. 8(6), 2000),
// as in the original firmware (rig-facts.md: 32 samples, 3 counts, 1 ms). For window lengths n = 1, 2, ... it fits
// the line through the newest sample y_0 and y_n (slope (y_0 - y_n) / (n T)) and keeps the longest n for which
// every sample in between lies within +-d of that line; the estimate is that slope.
// On a constant-rate input quantized to whole counts (floor: q = y - f, f in [0, 1)) the line through two quantized
// samples stays within 1 count of every quantized sample between them, so with d >= 1 the full window (N - 1 intervals)
// is used and |slope error| = |f_n - f_0| / ((N - 1) T) < 1 count / ((N - 1) T).
// Best fit (`best_fit = true`, the firmware's variant, same paper): the slope of window n is the least-squares slope
// over its n + 1 samples, and the window fits when every sample lies within +-d of that least-squares line.
class FoawEstimator {
 public:
  FoawEstimator(int window_samples, double error_bound, bool best_fit = false);
  void reset();
  // Adds a position sample taken `period_s` after the previous one; returns the velocity (position units / s).
  double update(double position, double period_s);
  [[nodiscard]] double velocity() const { return velocity_; }
  [[nodiscard]] int last_window() const { return last_window_; }

 private:
  [[nodiscard]] double at(std::size_t age) const;  // age 0 = newest
  [[nodiscard]] double end_fit(const double* newest, double period_s);
  [[nodiscard]] double best_fit(const double* newest, double period_s);
  bool best_fit_;
  std::array<double, 2 * kMaxFoawWindow> buffer_{};  // mirrored ring (see encoders.cpp)
  std::size_t capacity_;
  std::size_t newest_ = 0;
  std::size_t size_ = 0;
  double error_bound_;
  double velocity_ = 0.0;
  int last_window_ = 0;
};

// A moving average over the last n values (1..16; 1 = pass-through), as the firmware after its FOAW (n = 5).
class MovingAverage {
 public:
  explicit MovingAverage(int samples);
  void reset();
  double update(double value);

 private:
  std::array<double, 16> window_{};
  std::size_t size_, next_ = 0, filled_ = 0;
  double sum_ = 0.0;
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
  [[nodiscard]] const FoawEstimator& foaw() const { return foaw_; }

 private:
  RearWheelEncoderConfig cfg_;
  double resolution_rad_;
  FoawEstimator foaw_;
  MovingAverage average_;
  std::int64_t counts_ = 0;
  std::int64_t previous_counts_ = 0;
  bool has_previous_ = false;
  double speed_mps_ = 0.0;
};

}  // namespace bikesim::sim
