#include "bikesim/sim/steering_assembly.hpp"

#include <algorithm>
#include <cmath>

namespace bikesim::sim {

SteeringAssembly::SteeringAssembly(const SteeringAssemblyConfig& cfg) : cfg_(cfg) {
  reset(cfg.initial_steer_rad, cfg.initial_steer_rate_radps);
}

void SteeringAssembly::reset(double angle_rad, double rate_radps) {
  s_ = SteeringState{};
  s_.upper_angle_rad = s_.motor_angle_rad = angle_rad;
  s_.upper_rate_radps = s_.motor_rate_radps = rate_radps;
}

double SteeringAssembly::end_stop_torque(double angle, double rate) const {
  const double limit = cfg_.end_stop_angle_rad;
  if (angle > limit) {  // pushes back, never pulls
    return std::min(0.0, -cfg_.end_stop_stiffness_Nm_per_rad * (angle - limit) - cfg_.end_stop_damping_Nms_per_rad * rate);
  }
  if (angle < -limit) {
    return std::max(0.0, -cfg_.end_stop_stiffness_Nm_per_rad * (angle + limit) - cfg_.end_stop_damping_Nms_per_rad * rate);
  }
  return 0.0;
}

double SteeringAssembly::spring_torque() const {
  return -cfg_.sensor_stiffness_Nm_per_rad * (s_.upper_angle_rad - s_.motor_angle_rad) -
         cfg_.sensor_damping_Nms_per_rad * (s_.upper_rate_radps - s_.motor_rate_radps);
}

void SteeringAssembly::step(double rider_torque_Nm, double motor_torque_Nm, double h_s) {
  const double friction = -cfg_.bearing_friction_Nms_per_rad * s_.motor_rate_radps;
  s_.end_stop_torque_Nm = end_stop_torque(s_.motor_angle_rad, s_.motor_rate_radps);
  if (cfg_.coupling == SteeringAssemblyConfig::Coupling::kRigid) {
    const double inertia = cfg_.upper_inertia_kgm2 + cfg_.motor_side_inertia_kgm2;
    const double accel = (rider_torque_Nm + motor_torque_Nm + friction + s_.end_stop_torque_Nm) / inertia;
    s_.motor_rate_radps += h_s * accel;
    s_.motor_angle_rad += h_s * s_.motor_rate_radps;
    s_.upper_rate_radps = s_.motor_rate_radps;
    s_.upper_angle_rad = s_.motor_angle_rad;
    s_.upper_accel_radps2 = accel;
    s_.sensor_torque_Nm = cfg_.upper_inertia_kgm2 * accel - rider_torque_Nm;
    return;
  }
  const double t_s = spring_torque();
  const double upper_accel = (rider_torque_Nm + t_s) / cfg_.upper_inertia_kgm2;
  const double motor_accel = (motor_torque_Nm - t_s + friction + s_.end_stop_torque_Nm) / cfg_.motor_side_inertia_kgm2;
  s_.upper_rate_radps += h_s * upper_accel;
  s_.motor_rate_radps += h_s * motor_accel;
  s_.upper_angle_rad += h_s * s_.upper_rate_radps;
  s_.motor_angle_rad += h_s * s_.motor_rate_radps;
  s_.upper_accel_radps2 = upper_accel;
  s_.sensor_torque_Nm = spring_torque();  // what the sensor transmits now, after the step
}

bool SteeringAssembly::beyond_end_stop() const { return std::abs(s_.motor_angle_rad) > cfg_.end_stop_angle_rad; }

}  // namespace bikesim::sim
