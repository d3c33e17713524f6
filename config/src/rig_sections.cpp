#include "bikesim/config/rig_sections.hpp"

#include <fmt/format.h>

#include "bikesim/config/config.hpp"
#include "bikesim/can/can_rig_config.hpp"
#include "bikesim/sim/config_validation.hpp"
#include "bikesim/core/units.hpp"

using bikesim::core::kRadPerDeg;

namespace bikesim::config {

namespace {

void read_steering(TableReader t, sim::SteeringAssemblyConfig& s) {
  using C = sim::SteeringAssemblyConfig::Coupling;
  s.coupling = t.choice("coupling", "spring", {"spring", "rigid"}) == "rigid" ? C::kRigid : C::kSpring;
  s.upper_inertia_kgm2 = t.number("upper_inertia_kgm2", s.upper_inertia_kgm2, 1e-6, 10.0);
  s.motor_side_inertia_kgm2 = t.number("motor_side_inertia_kgm2", s.motor_side_inertia_kgm2, 1e-6, 10.0);
  s.sensor_stiffness_Nm_per_rad = t.number("sensor_stiffness_Nm_per_rad", s.sensor_stiffness_Nm_per_rad, 10.0, 1e6);
  s.sensor_damping_Nms_per_rad = t.number("sensor_damping_Nms_per_rad", s.sensor_damping_Nms_per_rad, 0.0, 1e3);
  s.bearing_friction_Nms_per_rad = t.number("bearing_friction_Nms_per_rad", s.bearing_friction_Nms_per_rad, 0.0, 10.0);
  s.end_stop_angle_rad = t.number("end_stop_angle_deg", s.end_stop_angle_rad / kRadPerDeg, 1.0, 180.0) * kRadPerDeg;
  s.end_stop_stiffness_Nm_per_rad =
      t.number("end_stop_stiffness_Nm_per_rad", s.end_stop_stiffness_Nm_per_rad, 0.0, 1e5);
  s.end_stop_damping_Nms_per_rad = t.number("end_stop_damping_Nms_per_rad", s.end_stop_damping_Nms_per_rad, 0.0, 1e3);
  t.finish();
}

void read_drive(TableReader t, sim::DriveConfig& d) {
  d.command_lowpass_hz = t.number("command_lowpass_hz", d.command_lowpass_hz, 0.0, 1e4);
  d.proportional_gain_Nm_per_radps =
      t.number("proportional_gain_Nm_per_radps", d.proportional_gain_Nm_per_radps, 0.0, 1e4);
  d.integral_gain_Nm_per_rad = t.number("integral_gain_Nm_per_rad", d.integral_gain_Nm_per_rad, 0.0, 1e6);
  d.torque_limit_Nm = t.number("torque_limit_Nm", d.torque_limit_Nm, 0.01, 100.0);
  d.max_velocity_radps = t.number("max_velocity_radps", d.max_velocity_radps, 0.01, 1000.0);
  d.quick_stop_rate_threshold_radps =
      t.number("quick_stop_rate_threshold_radps", d.quick_stop_rate_threshold_radps, 1e-6, 10.0);
  d.quick_stop_hold_s = t.number("quick_stop_hold_s", d.quick_stop_hold_s, 0.0, 10.0);
  d.quick_stop_timeout_s = t.number("quick_stop_timeout_s", d.quick_stop_timeout_s, 1e-3, 10.0);
  t.finish();
}

void read_torque_sensor(TableReader t, sim::TorqueSensorConfig& s) {
  s.full_scale_Nm = t.number("full_scale_Nm", s.full_scale_Nm, 0.01, 1000.0);
  s.adc_bits = static_cast<int>(t.integer("adc_bits", s.adc_bits, 8, 24));
  s.adc_zero_counts = static_cast<int>(t.integer("adc_zero_counts", s.adc_zero_counts, 0, (1 << 24) - 1));
  s.adc_rate_hz = t.number("adc_rate_hz", s.adc_rate_hz, 100.0, 1e6);
  s.average_samples = static_cast<int>(t.integer("average_samples", s.average_samples, 1, 16));
  s.torque_noise_std_Nm = t.number("torque_noise_std_Nm", s.torque_noise_std_Nm, 0.0, 10.0);
  s.torque_offset_Nm = t.number("torque_offset_Nm", s.torque_offset_Nm, -43.0, 43.0);
  s.sign = static_cast<int>(t.integer("sign", s.sign, -1, 1));
  if (s.sign == 0) t.fail("sign", "0", "must be 1 (eq. 2's sign) or -1 (an inverted sensor)");
  t.finish();
}

void read_encoders(TableReader steer, TableReader wheel, sim::VirtualRigConfig& c) {
  using L = sim::SteerEncoderConfig::Location;
  c.steer_encoder.counts_per_rev = steer.integer("counts_per_rev", c.steer_encoder.counts_per_rev, 16, 1'000'000'000);
  c.steer_encoder.location =
      steer.choice("location", "motor_side", {"motor_side", "upper_assembly"}) == "upper_assembly" ? L::kUpperAssembly
                                                                                                  : L::kMotorSide;
  steer.finish();
  using E = sim::RearWheelEncoderConfig::Estimator;
  auto& w = c.rear_wheel;
  w.counts_per_rev = wheel.integer("counts_per_rev", w.counts_per_rev, 1, 1'000'000'000);
  w.wheel_radius_m = wheel.number("wheel_radius_m", w.wheel_radius_m, 0.01, 2.0);
  w.estimator = wheel.choice("estimator", "foaw", {"foaw", "difference"}) == "difference" ? E::kDifference : E::kFoaw;
  w.foaw_window_samples = static_cast<int>(wheel.integer("foaw_window_samples", w.foaw_window_samples, 2, 64));
  w.foaw_error_counts = wheel.number("foaw_error_counts", w.foaw_error_counts, 1e-3, 1000.0);
  w.foaw_best_fit = wheel.choice("foaw_fit", "end", {"end", "best"}) == "best";
  w.average_samples = static_cast<int>(wheel.integer("average_samples", w.average_samples, 1, 16));
  wheel.finish();
}

void read_speed_profile(TableReader t, sim::SpeedProfileConfig& s) {
  using K = sim::SpeedProfileConfig::Kind;
  const std::string kind = t.choice("kind", "constant", {"constant", "ramp", "table"});
  s.kind = kind == "ramp" ? K::kRamp : kind == "table" ? K::kTable : K::kConstant;
  s.constant_mps = t.number("constant_mps", s.constant_mps, -20.0, 20.0);
  s.ramp_v0_mps = t.number("ramp_v0_mps", s.ramp_v0_mps, -20.0, 20.0);
  s.ramp_v1_mps = t.number("ramp_v1_mps", s.ramp_v1_mps, -20.0, 20.0);
  s.ramp_start_s = t.number("ramp_start_s", s.ramp_start_s, 0.0, 1e6);
  s.ramp_duration_s = t.number("ramp_duration_s", s.ramp_duration_s, 0.0, 1e6);
  // kind = "table": table_t_s and table_v_mps, two arrays of equal length (1..64 points), t strictly increasing.
  if (s.kind == K::kTable || t.has("table_t_s") || t.has("table_v_mps")) {
    const auto ts = t.number_list("table_t_s", 1, sim::kMaxSpeedTablePoints, 0.0, 1e6);
    const auto vs = t.number_list("table_v_mps", ts.size(), ts.size(), -20.0, 20.0);
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (i > 0 && !(ts[i] > ts[i - 1]))
        t.fail("table_t_s", fmt::format("{} after {}", ts[i], ts[i - 1]), "times must be strictly increasing");
      s.table[i] = {ts[i], vs[i]};
    }
    s.table_size = ts.size();
  }
  t.finish();
}

template <typename T>
T int_key(TableReader& t, std::string_view key, T fallback, std::int64_t min, std::int64_t max) {
  return static_cast<T>(t.integer(key, static_cast<std::int64_t>(fallback), min, max));
}

void read_can(TableReader t, can::CanRigConfig& c) {
  c.interface = t.string("interface", c.interface);
  c.bitrate_bps = int_key(t, "bitrate_bps", c.bitrate_bps, 10'000, 1'000'000);
  c.cycle_period_us = int_key(t, "cycle_period_us", c.cycle_period_us, 100, 100'000);
  c.master_node_id = int_key(t, "master_node_id", c.master_node_id, 1, 127);
  c.drive_node_id = int_key(t, "drive_node_id", c.drive_node_id, 1, 127);
  c.sensor_node_id = int_key(t, "sensor_node_id", c.sensor_node_id, 1, 127);
  c.master_heartbeat_period_ms = int_key(t, "master_heartbeat_period_ms", c.master_heartbeat_period_ms, 1, 65535);
  c.drive_heartbeat_consumer_timeout_ms =
      int_key(t, "drive_heartbeat_consumer_timeout_ms", c.drive_heartbeat_consumer_timeout_ms, 1, 65535);
  c.node_heartbeat_period_ms = int_key(t, "node_heartbeat_period_ms", c.node_heartbeat_period_ms, 1, 65535);
  c.node_heartbeat_timeout_ms = int_key(t, "node_heartbeat_timeout_ms", c.node_heartbeat_timeout_ms, 1, 65535);
  c.sdo_timeout_ms = int_key(t, "sdo_timeout_ms", c.sdo_timeout_ms, 1, 10'000);
  c.boot_timeout_ms = int_key(t, "boot_timeout_ms", c.boot_timeout_ms, 10, 60'000);
  c.state_transition_timeout_ms = int_key(t, "state_transition_timeout_ms", c.state_transition_timeout_ms, 1, 10'000);
  c.disable_timeout_ms = int_key(t, "disable_timeout_ms", c.disable_timeout_ms, 1, 10'000);
  c.stale_cycles_to_fault = int_key(t, "stale_cycles_to_fault", c.stale_cycles_to_fault, 1, 10'000);
  c.drive_mode = t.choice("drive_mode", c.drive_mode, {"auto", "csv", "pv", "cst", "tq"});
  c.steer_encoder_counts_per_rev = t.number("steer_encoder_counts_per_rev", c.steer_encoder_counts_per_rev, 1.0, 1e9);
  c.velocity_units_per_count_per_s =
      t.number("velocity_units_per_count_per_s", c.velocity_units_per_count_per_s, 1e-9, 1e9);
  c.rated_torque_Nm = t.number("rated_torque_Nm", c.rated_torque_Nm, 1e-3, 1000.0);
  c.torque_actual_units_per_rated = t.number("torque_actual_units_per_rated", c.torque_actual_units_per_rated, 1e-3, 1e9);
  c.steer_angle_zero_counts = int_key(t, "steer_angle_zero_counts", c.steer_angle_zero_counts, INT32_MIN, INT32_MAX);
  c.max_steer_rate_radps = t.number("max_steer_rate_degps", c.max_steer_rate_radps / kRadPerDeg, 1.0, 2000.0) * kRadPerDeg;
  c.configure_sensor_pdo = t.boolean("configure_sensor_pdo", c.configure_sensor_pdo);
  c.sensor_torque_index = int_key(t, "sensor_torque_index", c.sensor_torque_index, 0x1000, 0xFFFF);
  c.sensor_torque_sub = int_key(t, "sensor_torque_sub", c.sensor_torque_sub, 0, 255);
  c.sensor_wheel_count_index = int_key(t, "sensor_wheel_count_index", c.sensor_wheel_count_index, 0x1000, 0xFFFF);
  c.sensor_wheel_count_sub = int_key(t, "sensor_wheel_count_sub", c.sensor_wheel_count_sub, 0, 255);
  c.steer_torque_Nm_per_count = t.number("steer_torque_Nm_per_count", c.steer_torque_Nm_per_count, -100.0, 100.0);
  c.steer_torque_zero_counts = int_key(t, "steer_torque_zero_counts", c.steer_torque_zero_counts, -32768, 32767);
  c.steer_torque_max_abs_counts = int_key(t, "steer_torque_max_abs_counts", c.steer_torque_max_abs_counts, 1, 32767);
  c.rear_wheel_counts_per_rev = t.number("rear_wheel_counts_per_rev", c.rear_wheel_counts_per_rev, 1.0, 1e9);
  c.rear_wheel_radius_m = t.number("rear_wheel_radius_m", c.rear_wheel_radius_m, 0.01, 2.0);
  c.speed_window_cycles = int_key(t, "speed_window_cycles", c.speed_window_cycles, 2, 64);
  c.speed_foaw_error_counts = t.number("speed_foaw_error_counts", c.speed_foaw_error_counts, 1e-3, 1000.0);
  c.speed_foaw_fit = t.choice("speed_foaw_fit", c.speed_foaw_fit, {"end", "best"});
  c.speed_average_samples = int_key(t, "speed_average_samples", c.speed_average_samples, 1, 16);
  if (const std::string problem = can::validate_can_rig_config(c); !problem.empty()) t.fail("", "this section", problem);
  t.finish();
}

}  // namespace

void read_rig_sections(TableReader& rig, Config& c) {
  auto& v = c.virtual_rig;
  // The haptic law decides the drive's mode for every backend (velocity, or torque for kinematic-torque).
  v.drive.torque_mode = c.can_rig.torque_mode = core::needs_torque_mode(c.simulator.haptic_law);
  TableReader vr = rig.sub("virtual");
  v.seed = static_cast<std::uint64_t>(vr.integer("seed", static_cast<std::int64_t>(v.seed), 0, INT64_MAX));
  v.sub_step_rate_hz = vr.number("sub_step_rate_hz", v.sub_step_rate_hz, 10000.0, 1e6);
  read_steering(vr.sub("steering"), v.steering);
  read_drive(vr.sub("drive"), v.drive);
  read_torque_sensor(vr.sub("torque_sensor"), v.torque_sensor);
  read_encoders(vr.sub("steer_encoder"), vr.sub("rear_wheel"), v);
  read_speed_profile(vr.sub("speed_profile"), v.speed_profile);
  {
    using K = sim::RiderConfig::Kind;
    TableReader r = vr.sub("rider");
    auto& rc = v.rider;
    const std::string kind = r.choice("kind", "hands-off", {"hands-off", "torque-script", "balance"});
    rc.kind = kind == "balance" ? K::kBalance : kind == "torque-script" ? K::kTorqueScript : K::kHandsOff;
    rc.torque_script_path = r.has("torque_script_path")
                                ? resolve_relative(c.source, r.string("torque_script_path", ""))
                                : r.string("torque_script_path", "");
    rc.torque_script_column = r.string("torque_script_column", rc.torque_script_column);
    rc.torque_script_scale = r.number("torque_script_scale", rc.torque_script_scale, -100.0, 100.0);
    rc.balance_delay_s = r.number("balance_delay_s", rc.balance_delay_s, 0.0, 1.0);
    rc.balance_roll_gain_Nm_per_rad = r.number("balance_roll_gain_Nm_per_rad", rc.balance_roll_gain_Nm_per_rad, -1e3, 1e3);
    rc.balance_roll_rate_gain_Nm_per_radps =
        r.number("balance_roll_rate_gain_Nm_per_radps", rc.balance_roll_rate_gain_Nm_per_radps, -1e3, 1e3);
    rc.balance_steer_rate_damping_Nm_per_radps =
        r.number("balance_steer_rate_damping_Nm_per_radps", rc.balance_steer_rate_damping_Nm_per_radps, -1e3, 1e3);
    rc.balance_torque_limit_Nm = r.number("balance_torque_limit_Nm", rc.balance_torque_limit_Nm, 0.01, 100.0);
    if (rc.kind == K::kTorqueScript && rc.torque_script_path.empty())
      r.fail("torque_script_path", "\"\"", "a torque-script rider needs a CSV file (columns t_s and T_Nm)");
    r.finish();
  }
  // The rig's initial handlebar state follows the model's x0 (the paper's Fig. 3a starts the bars at delta0).
  v.steering.initial_steer_rad = c.run.initial_state_deg[1] * kRadPerDeg;
  v.steering.initial_steer_rate_radps = c.run.initial_state_deg[3] * kRadPerDeg;
  if (auto problem = sim::validate(v)) vr.fail("", "this section", *problem);
  vr.finish();

  read_can(rig.sub("can"), c.can_rig);
}

}  // namespace bikesim::config
