#pragma once
// The steering shaft: motor side (rotor + lower shaft, I_m) and upper assembly (handlebar, stem, shaft above
// the torque sensor, I_u), coupled through the inline torque sensor (spring-damper) or rigidly.
//
// Sign convention (binding, seed eq. 2): the upper assembly obeys I_u * delta_u'' = T_rider + T_S, where T_S
// is the torque the sensor transmits to the upper assembly (= the sensor reading); the motor side feels -T_S.
// So the rider's torque is recovered as T_rider = I_u * delta_u'' - T_S (seed eq. 3).
//   spring:  T_S = -k (delta_u - delta_m) - c (delta_u' - delta_m')
//            I_u delta_u'' = T_rider + T_S,   I_m delta_m'' = T_motor - T_S - b delta_m' + T_endstop
//   rigid:   (I_u + I_m) delta'' = T_rider + T_motor - b delta' + T_endstop,   T_S = I_u delta'' - T_rider
// Integration: semi-implicit (symplectic) Euler, one call per sub-step. The end-stop acts on the motor side
// (the lower shaft's bearing on the frame).
#include <algorithm>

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
  // Advances by one sub-step of h_s seconds with constant torques (inline: 20 000 calls per simulated
  // second).
  void step(double rider_torque_Nm, double motor_torque_Nm, double h_s);

  [[nodiscard]] const SteeringState& state() const { return s_; }
  [[nodiscard]] bool beyond_end_stop() const;
  [[nodiscard]] const SteeringAssemblyConfig& config() const { return cfg_; }

 private:
  [[nodiscard]] double end_stop_torque(double angle, double rate) const;
  [[nodiscard]] double spring_torque() const;

  SteeringAssemblyConfig cfg_;
  // Reciprocals of the inertias, so that a sub-step multiplies: a division's latency sat on the chain
  // torque -> acceleration -> rate -> angle of every sub-step.
  double inv_upper_inertia_ = 0.0;
  double inv_motor_inertia_ = 0.0;
  double inv_rigid_inertia_ = 0.0;
  SteeringState s_{};
};

inline double SteeringAssembly::end_stop_torque(double angle, double rate) const {
  const double limit = cfg_.end_stop_angle_rad;
  if (angle > limit) {  // pushes back, never pulls
    return std::min(0.0, -cfg_.end_stop_stiffness_Nm_per_rad * (angle - limit) -
                             cfg_.end_stop_damping_Nms_per_rad * rate);
  }
  if (angle < -limit) {
    return std::max(0.0, -cfg_.end_stop_stiffness_Nm_per_rad * (angle + limit) -
                             cfg_.end_stop_damping_Nms_per_rad * rate);
  }
  return 0.0;
}

inline double SteeringAssembly::spring_torque() const {
  return -cfg_.sensor_stiffness_Nm_per_rad * (s_.upper_angle_rad - s_.motor_angle_rad) -
         cfg_.sensor_damping_Nms_per_rad * (s_.upper_rate_radps - s_.motor_rate_radps);
}

inline void SteeringAssembly::step(double rider_torque_Nm, double motor_torque_Nm, double h_s) {
  const double friction = -cfg_.bearing_friction_Nms_per_rad * s_.motor_rate_radps;
  s_.end_stop_torque_Nm = end_stop_torque(s_.motor_angle_rad, s_.motor_rate_radps);
  if (cfg_.coupling == SteeringAssemblyConfig::Coupling::kRigid) {
    const double accel =
        (rider_torque_Nm + motor_torque_Nm + friction + s_.end_stop_torque_Nm) * inv_rigid_inertia_;
    s_.motor_rate_radps += h_s * accel;
    s_.motor_angle_rad += h_s * s_.motor_rate_radps;
    s_.upper_rate_radps = s_.motor_rate_radps;
    s_.upper_angle_rad = s_.motor_angle_rad;
    s_.upper_accel_radps2 = accel;
    s_.sensor_torque_Nm = cfg_.upper_inertia_kgm2 * accel - rider_torque_Nm;
    return;
  }
  const double t_s = spring_torque();
  const double upper_accel = (rider_torque_Nm + t_s) * inv_upper_inertia_;
  const double motor_accel = (motor_torque_Nm - t_s + friction + s_.end_stop_torque_Nm) * inv_motor_inertia_;
  s_.upper_rate_radps += h_s * upper_accel;
  s_.motor_rate_radps += h_s * motor_accel;
  s_.upper_angle_rad += h_s * s_.upper_rate_radps;
  s_.motor_angle_rad += h_s * s_.motor_rate_radps;
  s_.upper_accel_radps2 = upper_accel;
  s_.sensor_torque_Nm = spring_torque();  // what the sensor transmits now, after the step
}

}  // namespace bikesim::sim
