#include <cmath>
#include <sstream>

#include "bikesim/config/rig_checks.hpp"

namespace bikesim::config {
namespace {

// Closed/open interval check; `lo_open`/`hi_open` make the bound exclusive.
void range(const char* name, double v, double lo, double hi, bool lo_open = false, bool hi_open = false) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (ok) return;
  std::ostringstream os;
  os.precision(10);
  os << name << " = " << v << ": allowed " << (lo_open ? '(' : '[') << lo << ", " << hi
     << (hi_open ? ')' : ']');
  throw ConfigError(os.str());
}

// Explicit sub-step stability of the sensor mode: omega*h < 0.5 and h*c/I_reduced < 1 (semi-implicit Euler is
// stable for omega*h < 2; the margins keep the integration accurate).
void check_sensor_spring(const SteeringAssemblyConfig& s, double sub_step_rate_hz) {
  const double h = 1.0 / sub_step_rate_hz;
  const double inv_inertia = 1.0 / s.upper_inertia_kgm2 + 1.0 / s.motor_side_inertia_kgm2;
  const double omega_h = std::sqrt(s.sensor_stiffness_Nm_per_rad * inv_inertia) * h;
  const double damping_h = s.sensor_damping_Nms_per_rad * inv_inertia * h;
  if (omega_h < 0.5 && damping_h < 1.0) return;
  std::ostringstream os;
  os << "steering.sensor_stiffness_Nm_per_rad / sensor_damping_Nms_per_rad too stiff for sub_step_rate_hz = "
     << sub_step_rate_hz << " (omega*h = " << omega_h << ", c*h/I = " << damping_h
     << "): allowed omega*h < 0.5 and c*h/I < 1; raise sub_step_rate_hz or lower the stiffness";
  throw ConfigError(os.str());
}

void check_steering(const SteeringAssemblyConfig& s, double sub_step_rate_hz) {
  range("steering.upper_inertia_kgm2", s.upper_inertia_kgm2, kInertiaMinKgm2, kInertiaMaxKgm2);
  range("steering.motor_side_inertia_kgm2", s.motor_side_inertia_kgm2, kInertiaMinKgm2, kInertiaMaxKgm2);
  range("steering.sensor_stiffness_Nm_per_rad", s.sensor_stiffness_Nm_per_rad, 10.0, 1e6);
  range("steering.sensor_damping_Nms_per_rad", s.sensor_damping_Nms_per_rad, 0.0, 1e3);
  range("steering.bearing_friction_Nms_per_rad", s.bearing_friction_Nms_per_rad, 0.0, 10.0);
  range("steering.end_stop_angle_rad", s.end_stop_angle_rad, 0.0, kPi, true);
  range("steering.end_stop_stiffness_Nm_per_rad", s.end_stop_stiffness_Nm_per_rad, 0.0, 1e5);
  range("steering.end_stop_damping_Nms_per_rad", s.end_stop_damping_Nms_per_rad, 0.0, 1e3);
  range("steering.initial_steer_rad", s.initial_steer_rad, -kPi, kPi);
  range("steering.initial_steer_rate_radps", s.initial_steer_rate_radps, -50.0, 50.0);
  if (s.coupling == SteeringAssemblyConfig::Coupling::kSpring) check_sensor_spring(s, sub_step_rate_hz);
}

void check_drive(const DriveConfig& d) {
  range("drive.command_lowpass_hz", d.command_lowpass_hz, 0.0, 1e4);
  range("drive.proportional_gain_Nm_per_radps", d.proportional_gain_Nm_per_radps, 0.0, 1e4);
  range("drive.integral_gain_Nm_per_rad", d.integral_gain_Nm_per_rad, 0.0, 1e6);
  range("drive.torque_limit_Nm", d.torque_limit_Nm, 0.0, 100.0, true);
  range("drive.max_velocity_radps", d.max_velocity_radps, 0.0, 1000.0, true);
  range("drive.quick_stop_rate_threshold_radps", d.quick_stop_rate_threshold_radps, 0.0, 10.0, true);
  range("drive.quick_stop_hold_s", d.quick_stop_hold_s, 0.0, 10.0);
  range("drive.quick_stop_timeout_s", d.quick_stop_timeout_s, 0.0, 10.0, true);
}

void check_torque_sensor(const TorqueSensorConfig& t, double sub_step_rate_hz) {
  range("torque_sensor.full_scale_Nm", t.full_scale_Nm, 0.0, 1000.0, true);
  range("torque_sensor.adc_bits", t.adc_bits, 8, 24);
  range("torque_sensor.adc_zero_counts", t.adc_zero_counts, 0, std::ldexp(1.0, t.adc_bits) - 1.0);
  range("torque_sensor.adc_rate_hz", t.adc_rate_hz, 100.0, 1e6);
  range("torque_sensor.adc_rate_hz", t.adc_rate_hz, 100.0, sub_step_rate_hz);
  range("torque_sensor.average_samples", t.average_samples, 1, 16);
  range("torque_sensor.torque_noise_std_Nm", t.torque_noise_std_Nm, 0.0, 10.0);
  range("torque_sensor.torque_offset_Nm", t.torque_offset_Nm, -43.0, 43.0);
  if (t.sign != 1 && t.sign != -1)
    throw ConfigError("torque_sensor.sign = " + std::to_string(t.sign) + ": allowed -1, 1");
}

void check_encoders(const VirtualRigConfig& c) {
  range("steer_encoder.counts_per_rev", static_cast<double>(c.steer_encoder.counts_per_rev), 16.0, 1e9);
  const auto& r = c.rear_wheel;
  range("rear_wheel.counts_per_rev", static_cast<double>(r.counts_per_rev), 1.0, 1e9);
  range("rear_wheel.wheel_radius_m", r.wheel_radius_m, 0.0, 2.0, true);
  range("rear_wheel.foaw_window_samples", r.foaw_window_samples, 2, static_cast<double>(kMaxFoawWindow));
  range("rear_wheel.foaw_error_counts", r.foaw_error_counts, 0.0, 1000.0, true);
  range("rear_wheel.average_samples", r.average_samples, 1, 16);
}

void check_speed_table(const SpeedProfileConfig& p) {
  range("speed_profile.table_size", static_cast<double>(p.table_size), 1.0,
        static_cast<double>(kMaxSpeedTablePoints));
  for (std::size_t i = 0; i < p.table_size; ++i) {
    const std::string at = "speed_profile.table[" + std::to_string(i) + "]";
    range((at + ".t_s").c_str(), p.table[i].t_s, -1e9, 1e9);
    range((at + ".v_mps").c_str(), p.table[i].v_mps, -20.0, 20.0);
    if (i > 0 && !(p.table[i].t_s > p.table[i - 1].t_s)) {
      throw ConfigError(at + ".t_s = " + std::to_string(p.table[i].t_s) +
                        ": allowed strictly greater than the previous point's t_s (" +
                        std::to_string(p.table[i - 1].t_s) + ")");
    }
  }
}

void check_speed_profile(const SpeedProfileConfig& p) {
  switch (p.kind) {
    case SpeedProfileConfig::Kind::kConstant:
      range("speed_profile.constant_mps", p.constant_mps, -20.0, 20.0);
      break;
    case SpeedProfileConfig::Kind::kRamp:
      range("speed_profile.ramp_v0_mps", p.ramp_v0_mps, -20.0, 20.0);
      range("speed_profile.ramp_v1_mps", p.ramp_v1_mps, -20.0, 20.0);
      range("speed_profile.ramp_start_s", p.ramp_start_s, 0.0, 1e6);
      range("speed_profile.ramp_duration_s", p.ramp_duration_s, 0.0, 1e6);
      break;
    case SpeedProfileConfig::Kind::kTable: check_speed_table(p); break;
  }
}

void check_rider(const RiderConfig& rd) {
  range("rider.torque_script_scale", rd.torque_script_scale, -100.0, 100.0);
  range("rider.balance_delay_s", rd.balance_delay_s, 0.0,
        static_cast<double>(kMaxRiderDelaySamples - 1) * 1e-3);
  range("rider.balance_roll_gain_Nm_per_rad", rd.balance_roll_gain_Nm_per_rad, -1e3, 1e3);
  range("rider.balance_roll_rate_gain_Nm_per_radps", rd.balance_roll_rate_gain_Nm_per_radps, -1e3, 1e3);
  range("rider.balance_steer_rate_damping_Nm_per_radps", rd.balance_steer_rate_damping_Nm_per_radps, -1e3,
        1e3);
  range("rider.balance_torque_limit_Nm", rd.balance_torque_limit_Nm, 0.0, 100.0, true);
  if (rd.kind == RiderConfig::Kind::kTorqueScript && rd.torque_script_path.empty())
    throw ConfigError(
        "rider.torque_script_path is empty: allowed the path of a CSV file when rider.kind = torque-script");
}

}  // namespace

void check_virtual_rig(const VirtualRigConfig& c) {
  range("sub_step_rate_hz", c.sub_step_rate_hz, 10000.0, 1e6);
  check_steering(c.steering, c.sub_step_rate_hz);
  check_drive(c.drive);
  check_torque_sensor(c.torque_sensor, c.sub_step_rate_hz);
  check_encoders(c);
  check_speed_profile(c.speed_profile);
  check_rider(c.rider);
}

}  // namespace bikesim::config
