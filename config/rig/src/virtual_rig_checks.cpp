#include <cmath>
#include <sstream>

#include "bikesim/config/rig_checks.hpp"

namespace bikesim::config {
namespace {

// The ranges of single keys are the schema's (config/src/schema_virtual_rig.cpp); these checks are what a
// range cannot say: bounds set by another field, limits of the rig's own buffers, "not 0".

// [lo, hi], a bound that depends on another field or on a buffer's size.
void range(const char* name, double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  std::ostringstream os;
  os.precision(10);
  os << name << " = " << v << ": allowed [" << lo << ", " << hi << ']';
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

// The ADC's zero within its bits, and its rate within the sub-step grid it samples on.
void check_torque_sensor(const TorqueSensorConfig& t, double sub_step_rate_hz) {
  range("torque_sensor.adc_zero_counts", t.adc_zero_counts, 0, std::ldexp(1.0, t.adc_bits) - 1.0);
  if (!(t.adc_rate_hz <= sub_step_rate_hz)) {
    std::ostringstream os;
    os << "torque_sensor.adc_rate_hz = " << t.adc_rate_hz << ": allowed at most sub_step_rate_hz ("
       << sub_step_rate_hz << ")";
    throw ConfigError(os.str());
  }
  if (t.sign != 1 && t.sign != -1)
    throw ConfigError("torque_sensor.sign = " + std::to_string(t.sign) + ": allowed -1, 1");
}

// The FOAW window against the estimator's buffer (an implementation limit; the estimator would clamp it).
void check_rear_wheel(const RearWheelEncoderConfig& r) {
  if (r.foaw_window_samples > static_cast<int>(kMaxFoawWindow)) {
    throw ConfigError("rear_wheel.foaw_window_samples = " + std::to_string(r.foaw_window_samples) +
                      ": allowed at most " + std::to_string(kMaxFoawWindow) +
                      " (the FOAW estimator's buffer)");
  }
}

// The table's points against its array, and the times strictly increasing (the rollers interpolate between
// neighbours).
void check_speed_table(const SpeedProfileConfig& p) {
  range("speed_profile.table_size", static_cast<double>(p.table_size), 1.0,
        static_cast<double>(kMaxSpeedTablePoints));
  for (std::size_t i = 1; i < p.table_size; ++i) {
    if (!(p.table[i].t_s > p.table[i - 1].t_s)) {
      throw ConfigError("speed_profile.table[" + std::to_string(i) +
                        "].t_s = " + std::to_string(p.table[i].t_s) +
                        ": allowed strictly greater than the previous point's t_s (" +
                        std::to_string(p.table[i - 1].t_s) + ")");
    }
  }
}

// The delay against the rider's ring buffer (an implementation limit: one sample a millisecond), and the
// CSV a torque-script rider needs.
void check_rider(const RiderConfig& rd) {
  range("rider.balance_delay_s", rd.balance_delay_s, 0.0,
        static_cast<double>(kMaxRiderDelaySamples - 1) * 1e-3);
  if (rd.kind == RiderConfig::Kind::kTorqueScript && rd.torque_script_path.empty())
    throw ConfigError(
        "rider.torque_script_path is empty: allowed the path of a CSV file when rider.kind = torque-script");
}

}  // namespace

void check_virtual_rig(const VirtualRigConfig& c) {
  if (c.steering.coupling == SteeringAssemblyConfig::Coupling::kSpring)
    check_sensor_spring(c.steering, c.sub_step_rate_hz);
  check_torque_sensor(c.torque_sensor, c.sub_step_rate_hz);
  check_rear_wheel(c.rear_wheel);
  if (c.speed_profile.kind == SpeedProfileConfig::Kind::kTable) check_speed_table(c.speed_profile);
  check_rider(c.rider);
}

}  // namespace bikesim::config
