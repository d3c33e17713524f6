#pragma once
// The inline steer torque sensor and its ADC (rig-facts.md): each ADC sample is
//   adc = clamp(round((T_true + offset + noise) / lsb) + zero, 0, 2^bits - 1),  lsb = full_scale / 2^(bits-1)
// and the reading is the mean of the last `average_samples` values (adc - zero) * lsb. Noise is Gaussian and
// seeded.
#include <array>
#include <cstdint>

#include "bikesim/sim/gaussian_noise.hpp"
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

inline constexpr std::size_t kMaxTorqueAverageSamples = 16;

class TorqueSensor {
 public:
  TorqueSensor(const TorqueSensorConfig& cfg, std::uint64_t seed);

  void reset(std::uint64_t seed);
  // One ADC conversion of the true transmitted torque.
  void sample(double true_torque_Nm);

  // Mean of the last `average_samples` conversions (of the ones taken so far, 0 before the first).
  [[nodiscard]] double reading_Nm() const;
  [[nodiscard]] int last_counts() const { return last_counts_; }
  // A conversion inside the averaging window hit a rail of the ADC.
  [[nodiscard]] bool saturated() const { return saturated_in_window_ > 0; }
  [[nodiscard]] double lsb_Nm() const { return lsb_; }
  // Converts counts as the firmware does: (adc - zero) * full_scale / 2^(bits-1).
  [[nodiscard]] double counts_to_Nm(int counts) const { return (counts - cfg_.adc_zero_counts) * lsb_; }

 private:
  TorqueSensorConfig cfg_;
  GaussianNoise noise_;
  double lsb_;
  double counts_per_Nm_;  // 1 / lsb_: a multiply per conversion instead of a division
  int max_counts_;
  std::array<int, kMaxTorqueAverageSamples> window_{};
  std::array<bool, kMaxTorqueAverageSamples> rail_{};
  std::size_t next_ = 0;
  std::size_t filled_ = 0;
  long sum_counts_ = 0;  // sum of (adc - zero) over the window
  int saturated_in_window_ = 0;
  int last_counts_ = 0;
};

}  // namespace bikesim::sim
