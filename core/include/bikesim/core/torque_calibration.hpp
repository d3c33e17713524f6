#pragma once
// The math of `bikesimctl calibrate` (no I/O): the torque sensor's zero from a hands-off recording, and its
// sign from a recording in which the operator twists the free handlebars (drive disabled).
//
// Sign (seed eq. 2): the upper assembly obeys I_u delta'' = T_rider + T_S. With the drive disabled the motor
// side (rotor and lower shaft, inertia I_m) is driven by the sensor alone, I_m delta'' = -T_S, so a twist
// gives T_S = -I_m delta'': the slope of T_S over the measured steer acceleration is negative, about -I_m
// (0.0828 - 0.0413 = 0.0415 kg m^2 on the original rig, rig-facts.md). A positive slope means an inverted
// sensor.
#include <cstddef>
#include <vector>

namespace bikesim::core {

struct TorqueZeroEstimate {
  std::size_t samples = 0;
  double mean_Nm = 0.0;          // the offset: the reading at zero torque
  double std_Nm = 0.0;           // its spread (sample standard deviation)
  double steer_range_rad = 0.0;  // max - min of the measured steer: how much the bars moved
};

[[nodiscard]] TorqueZeroEstimate estimate_torque_zero(const std::vector<double>& torque_Nm,
                                                      const std::vector<double>& steer_rad);

struct TorqueSignEstimate {
  std::size_t samples = 0;        // acceleration samples used
  double slope_kgm2 = 0.0;        // least-squares slope of T_S over delta'' [N m / (rad/s^2)]
  double correlation = 0.0;       // Pearson correlation of the two
  double accel_std_radps2 = 0.0;  // how hard the bars were twisted
  [[nodiscard]] bool agrees_with_eq2() const { return slope_kgm2 < 0.0; }
};

// delta'' by central second differences over `stride` samples of period dt_s (which smooths the encoder's
// quantization), T_S weighted with the same triangular kernel, so that both describe the same interval.
[[nodiscard]] TorqueSignEstimate estimate_torque_sign(const std::vector<double>& torque_Nm,
                                                      const std::vector<double>& steer_rad, double dt_s,
                                                      int stride);

}  // namespace bikesim::core
