#include "bikesim/sim/config_validation.hpp"

#include <cmath>
#include <sstream>

namespace bikesim::sim {
namespace {

struct Checker {
  std::optional<std::string> error;

  // Closed/open interval check; `lo_open`/`hi_open` make the bound exclusive.
  void range(const char* name, double v, double lo, double hi, bool lo_open = false, bool hi_open = false) {
    if (error) return;
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) {
      std::ostringstream os;
      os.precision(10);
      os << name << " = " << v << ": allowed " << (lo_open ? '(' : '[') << lo << ", " << hi << (hi_open ? ')' : ']');
      error = os.str();
    }
  }
  void fail(const std::string& what) {
    if (!error) error = what;
  }
};

}  // namespace

std::optional<std::string> validate(const VirtualRigConfig& c) {
  Checker k;
  k.range("sub_step_rate_hz", c.sub_step_rate_hz, 10000.0, 1e6);

  const auto& s = c.steering;
  k.range("steering.upper_inertia_kgm2", s.upper_inertia_kgm2, 0.0, 10.0, true);
  k.range("steering.motor_side_inertia_kgm2", s.motor_side_inertia_kgm2, 0.0, 10.0, true);
  k.range("steering.sensor_stiffness_Nm_per_rad", s.sensor_stiffness_Nm_per_rad, 10.0, 1e6);
  k.range("steering.sensor_damping_Nms_per_rad", s.sensor_damping_Nms_per_rad, 0.0, 1e3);
  k.range("steering.bearing_friction_Nms_per_rad", s.bearing_friction_Nms_per_rad, 0.0, 10.0);
  k.range("steering.end_stop_angle_rad", s.end_stop_angle_rad, 0.0, kPi, true);
  k.range("steering.end_stop_stiffness_Nm_per_rad", s.end_stop_stiffness_Nm_per_rad, 0.0, 1e5);
  k.range("steering.end_stop_damping_Nms_per_rad", s.end_stop_damping_Nms_per_rad, 0.0, 1e3);
  k.range("steering.initial_steer_rad", s.initial_steer_rad, -kPi, kPi);
  k.range("steering.initial_steer_rate_radps", s.initial_steer_rate_radps, -50.0, 50.0);
  if (!k.error && s.coupling == SteeringAssemblyConfig::Coupling::kSpring) {
    // Explicit sub-step stability of the sensor mode: omega*h < 0.5 and h*c/I_reduced < 1 (semi-implicit Euler is
    // stable for omega*h < 2; the margins keep the integration accurate).
    const double h = 1.0 / c.sub_step_rate_hz;
    const double inv_inertia = 1.0 / s.upper_inertia_kgm2 + 1.0 / s.motor_side_inertia_kgm2;
    const double omega_h = std::sqrt(s.sensor_stiffness_Nm_per_rad * inv_inertia) * h;
    const double damping_h = s.sensor_damping_Nms_per_rad * inv_inertia * h;
    if (omega_h >= 0.5 || damping_h >= 1.0) {
      std::ostringstream os;
      os << "steering.sensor_stiffness_Nm_per_rad / sensor_damping_Nms_per_rad too stiff for sub_step_rate_hz = "
         << c.sub_step_rate_hz << " (omega*h = " << omega_h << ", c*h/I = " << damping_h
         << "): allowed omega*h < 0.5 and c*h/I < 1; raise sub_step_rate_hz or lower the stiffness";
      k.fail(os.str());
    }
  }

  const auto& d = c.drive;
  k.range("drive.command_lowpass_hz", d.command_lowpass_hz, 0.0, 1e4);
  k.range("drive.proportional_gain_Nm_per_radps", d.proportional_gain_Nm_per_radps, 0.0, 1e4);
  k.range("drive.integral_gain_Nm_per_rad", d.integral_gain_Nm_per_rad, 0.0, 1e6);
  k.range("drive.torque_limit_Nm", d.torque_limit_Nm, 0.0, 100.0, true);
  k.range("drive.max_velocity_radps", d.max_velocity_radps, 0.0, 1000.0, true);
  k.range("drive.quick_stop_rate_threshold_radps", d.quick_stop_rate_threshold_radps, 0.0, 10.0, true);
  k.range("drive.quick_stop_hold_s", d.quick_stop_hold_s, 0.0, 10.0);
  k.range("drive.quick_stop_timeout_s", d.quick_stop_timeout_s, 0.0, 10.0, true);

  const auto& t = c.torque_sensor;
  k.range("torque_sensor.full_scale_Nm", t.full_scale_Nm, 0.0, 1000.0, true);
  k.range("torque_sensor.adc_bits", t.adc_bits, 8, 24);
  if (!k.error) k.range("torque_sensor.adc_zero_counts", t.adc_zero_counts, 0, std::ldexp(1.0, t.adc_bits) - 1.0);
  k.range("torque_sensor.adc_rate_hz", t.adc_rate_hz, 100.0, 1e6);
  if (!k.error) k.range("torque_sensor.adc_rate_hz", t.adc_rate_hz, 100.0, c.sub_step_rate_hz);
  k.range("torque_sensor.average_samples", t.average_samples, 1, 16);
  k.range("torque_sensor.torque_noise_std_Nm", t.torque_noise_std_Nm, 0.0, 10.0);
  k.range("torque_sensor.torque_offset_Nm", t.torque_offset_Nm, -43.0, 43.0);
  if (t.sign != 1 && t.sign != -1) k.fail("torque_sensor.sign = " + std::to_string(t.sign) + ": allowed -1, 1");

  k.range("steer_encoder.counts_per_rev", static_cast<double>(c.steer_encoder.counts_per_rev), 16.0, 1e9);

  const auto& r = c.rear_wheel;
  k.range("rear_wheel.counts_per_rev", static_cast<double>(r.counts_per_rev), 1.0, 1e9);
  k.range("rear_wheel.wheel_radius_m", r.wheel_radius_m, 0.0, 2.0, true);
  k.range("rear_wheel.foaw_window_samples", r.foaw_window_samples, 2, static_cast<double>(kMaxFoawWindow));
  k.range("rear_wheel.foaw_error_counts", r.foaw_error_counts, 0.0, 1000.0, true);
  k.range("rear_wheel.average_samples", r.average_samples, 1, 16);

  const auto& p = c.speed_profile;
  switch (p.kind) {
    case SpeedProfileConfig::Kind::kConstant:
      k.range("speed_profile.constant_mps", p.constant_mps, -20.0, 20.0);
      break;
    case SpeedProfileConfig::Kind::kRamp:
      k.range("speed_profile.ramp_v0_mps", p.ramp_v0_mps, -20.0, 20.0);
      k.range("speed_profile.ramp_v1_mps", p.ramp_v1_mps, -20.0, 20.0);
      k.range("speed_profile.ramp_start_s", p.ramp_start_s, 0.0, 1e6);
      k.range("speed_profile.ramp_duration_s", p.ramp_duration_s, 0.0, 1e6);
      break;
    case SpeedProfileConfig::Kind::kTable:
      k.range("speed_profile.table_size", static_cast<double>(p.table_size), 1.0, static_cast<double>(kMaxSpeedTablePoints));
      for (std::size_t i = 0; !k.error && i < p.table_size; ++i) {
        const std::string at = "speed_profile.table[" + std::to_string(i) + "]";
        k.range((at + ".t_s").c_str(), p.table[i].t_s, -1e9, 1e9);
        k.range((at + ".v_mps").c_str(), p.table[i].v_mps, -20.0, 20.0);
        if (!k.error && i > 0 && !(p.table[i].t_s > p.table[i - 1].t_s)) {
          k.fail(at + ".t_s = " + std::to_string(p.table[i].t_s) + ": allowed strictly greater than the previous point's t_s (" +
                 std::to_string(p.table[i - 1].t_s) + ")");
        }
      }
      break;
  }

  const auto& rd = c.rider;
  k.range("rider.torque_script_scale", rd.torque_script_scale, -100.0, 100.0);
  k.range("rider.balance_delay_s", rd.balance_delay_s, 0.0, static_cast<double>(kMaxRiderDelaySamples - 1) * 1e-3);
  k.range("rider.balance_roll_gain_Nm_per_rad", rd.balance_roll_gain_Nm_per_rad, -1e3, 1e3);
  k.range("rider.balance_roll_rate_gain_Nm_per_radps", rd.balance_roll_rate_gain_Nm_per_radps, -1e3, 1e3);
  k.range("rider.balance_steer_rate_damping_Nm_per_radps", rd.balance_steer_rate_damping_Nm_per_radps, -1e3, 1e3);
  k.range("rider.balance_torque_limit_Nm", rd.balance_torque_limit_Nm, 0.0, 100.0, true);
  if (!k.error && rd.kind == RiderConfig::Kind::kTorqueScript && rd.torque_script_path.empty()) {
    k.fail("rider.torque_script_path is empty: allowed the path of a CSV file when rider.kind = torque-script");
  }
  return k.error;
}

}  // namespace bikesim::sim
