#pragma once
// The steering shaft: motor side (rotor + lower shaft, I_m) and upper assembly (handlebar, stem, shaft above the torque
// sensor, I_u), coupled through the inline torque sensor (spring-damper) or rigidly.
//
// Sign convention (binding, seed eq. 2): the upper assembly obeys I_u * delta_u'' = T_rider + T_S, where T_S is the
// torque the sensor transmits to the upper assembly (= the sensor reading); the motor side feels -T_S. So the rider's
// torque is recovered as T_rider = I_u * delta_u'' - T_S (seed eq. 3).
//   spring:  T_S = -k (delta_u - delta_m) - c (delta_u' - delta_m')
//            I_u delta_u'' = T_rider + T_S,   I_m delta_m'' = T_motor - T_S - b delta_m' + T_endstop
//   rigid:   (I_u + I_m) delta'' = T_rider + T_motor - b delta' + T_endstop,   T_S = I_u delta'' - T_rider
// Integration: semi-implicit (symplectic) Euler, one call per sub-step. The end-stop acts on the motor side (the lower
// shaft's bearing on the frame).
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

struct SteeringState {
  double upper_angle_rad = 0.0;
  double upper_rate_radps = 0.0;
  double upper_accel_radps2 = 0.0;  // of the last sub-step
  double motor_angle_rad = 0.0;
  double motor_rate_radps = 0.0;
  double sensor_torque_Nm = 0.0;    // T_S (true, before the sensor's ADC)
  double end_stop_torque_Nm = 0.0;  // of the last sub-step
};

class SteeringAssembly {
 public:
  explicit SteeringAssembly(const SteeringAssemblyConfig& cfg);

  // Both inertias at `angle_rad`, `rate_radps`, no twist.
  void reset(double angle_rad, double rate_radps);
  // Advances by one sub-step of h_s seconds with constant torques.
  void step(double rider_torque_Nm, double motor_torque_Nm, double h_s);

  [[nodiscard]] const SteeringState& state() const { return s_; }
  [[nodiscard]] bool beyond_end_stop() const;
  [[nodiscard]] const SteeringAssemblyConfig& config() const { return cfg_; }

 private:
  [[nodiscard]] double end_stop_torque(double angle, double rate) const;
  [[nodiscard]] double spring_torque() const;

  SteeringAssemblyConfig cfg_;
  SteeringState s_{};
};

}  // namespace bikesim::sim
