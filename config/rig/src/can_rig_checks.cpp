#include <cmath>
#include <cstdio>

#include "bikesim/config/choice_names.hpp"
#include "bikesim/config/rig_checks.hpp"

namespace bikesim::config {
namespace {
std::string range_error(const char* key, double value, const char* allowed) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "can.%s = %g: allowed %s", key, value, allowed);
  return buf;
}
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
// Each check below returns its first problem as a message, "" when none.

// The bus: interface name, bitrate, cycle period, the three node ids.
std::string bus_problem(const CanRigConfig& c) {
  if (c.interface.empty() || c.interface.size() >= 16) {
    return "can.interface = \"" + c.interface + "\": allowed a SocketCAN interface name of 1..15 characters";
  }
  if (!in(c.bitrate_bps, 10'000, 1'000'000))
    return range_error("bitrate_bps", c.bitrate_bps, "10000..1000000");
  if (!in(c.cycle_period_us, 100, 100'000))
    return range_error("cycle_period_us", c.cycle_period_us, "100..100000");
  struct Node {
    const char* key;
    unsigned id;
  } nodes[] = {{"master_node_id", c.master_node_id},
               {"drive_node_id", c.drive_node_id},
               {"sensor_node_id", c.sensor_node_id}};
  for (const auto& n : nodes) {
    if (!in(n.id, 1, 127)) return range_error(n.key, n.id, "1..127");
  }
  if (c.master_node_id == c.drive_node_id || c.master_node_id == c.sensor_node_id ||
      c.drive_node_id == c.sensor_node_id) {
    return "can.master_node_id, can.drive_node_id, can.sensor_node_id: allowed three distinct node ids, "
           "got " +
           std::to_string(c.master_node_id) + ", " + std::to_string(c.drive_node_id) + ", " +
           std::to_string(c.sensor_node_id);
  }
  return {};
}

// The timeouts, heartbeats and cycle counts, and the heartbeat relations between them.
std::string timing_problem(const CanRigConfig& c) {
  struct Ms {
    const char* key;
    double v, lo, hi;
  } ms[] = {{"master_heartbeat_period_ms", double(c.master_heartbeat_period_ms), 1, 65535},
            {"drive_heartbeat_consumer_timeout_ms", double(c.drive_heartbeat_consumer_timeout_ms), 1, 65535},
            {"node_heartbeat_period_ms", double(c.node_heartbeat_period_ms), 1, 65535},
            {"node_heartbeat_timeout_ms", double(c.node_heartbeat_timeout_ms), 1, 65535},
            {"sdo_timeout_ms", double(c.sdo_timeout_ms), 1, 10'000},
            {"boot_timeout_ms", double(c.boot_timeout_ms), 10, 60'000},
            {"state_transition_timeout_ms", double(c.state_transition_timeout_ms), 1, 10'000},
            {"disable_timeout_ms", double(c.disable_timeout_ms), 1, 10'000},
            {"stale_cycles_to_fault", double(c.stale_cycles_to_fault), 1, 10'000},
            {"speed_window_cycles", double(c.speed_window_cycles), 2, 64},
            {"speed_average_samples", double(c.speed_average_samples), 1, 16},
            {"steer_torque_max_abs_counts", double(c.steer_torque_max_abs_counts), 1, 32767}};
  for (const auto& m : ms) {
    if (!in(m.v, m.lo, m.hi)) {
      char allowed[64];
      std::snprintf(allowed, sizeof allowed, "%g..%g", m.lo, m.hi);
      return range_error(m.key, m.v, allowed);
    }
  }
  if (c.drive_heartbeat_consumer_timeout_ms <= c.master_heartbeat_period_ms) {
    return range_error("drive_heartbeat_consumer_timeout_ms", c.drive_heartbeat_consumer_timeout_ms,
                       "a value greater than can.master_heartbeat_period_ms");
  }
  if (c.node_heartbeat_timeout_ms <= c.node_heartbeat_period_ms) {
    return range_error("node_heartbeat_timeout_ms", c.node_heartbeat_timeout_ms,
                       "a value greater than can.node_heartbeat_period_ms");
  }
  return {};
}

// The drive mode against the haptic law, and the scale factors.
std::string drive_problem(const CanRigConfig& c) {
  using M = CanRigConfig::DriveMode;
  const bool torque_drive_mode = c.drive_mode == M::kCst || c.drive_mode == M::kTq;
  const bool velocity_drive_mode = c.drive_mode == M::kCsv || c.drive_mode == M::kPv;
  if ((c.torque_mode && velocity_drive_mode) || (!c.torque_mode && torque_drive_mode)) {
    return "can.drive_mode = \"" + std::string(kDriveModeNames[static_cast<std::size_t>(c.drive_mode)]) +
           "\": the haptic law (simulator.haptic_law) needs a " +
           (c.torque_mode ? "torque mode: allowed \"auto\", \"cst\", \"tq\""
                          : "velocity mode: allowed \"auto\", \"csv\", \"pv\"");
  }
  struct Pos {
    const char* key;
    double v;
  } pos[] = {{"steer_encoder_counts_per_rev", c.steer_encoder_counts_per_rev},
             {"velocity_units_per_count_per_s", c.velocity_units_per_count_per_s},
             {"rated_torque_Nm", c.rated_torque_Nm},
             {"torque_actual_units_per_rated", c.torque_actual_units_per_rated},
             {"max_steer_rate_radps", c.max_steer_rate_radps},
             {"rear_wheel_counts_per_rev", c.rear_wheel_counts_per_rev},
             {"rear_wheel_radius_m", c.rear_wheel_radius_m},
             {"speed_foaw_error_counts", c.speed_foaw_error_counts}};
  for (const auto& p : pos) {
    if (!(std::isfinite(p.v) && p.v > 0)) return range_error(p.key, p.v, "a finite value > 0");
  }
  if (!std::isfinite(c.steer_torque_Nm_per_count) || c.steer_torque_Nm_per_count == 0.0) {
    return range_error("steer_torque_Nm_per_count", c.steer_torque_Nm_per_count, "a finite value != 0");
  }
  return {};
}

std::string can_rig_problem(const CanRigConfig& c) {
  for (auto check : {bus_problem, timing_problem, drive_problem}) {
    if (std::string problem = check(c); !problem.empty()) return problem;
  }
  return {};
}

}  // namespace

void check_can_rig(const CanRigConfig& c) {
  if (std::string problem = can_rig_problem(c); !problem.empty()) throw ConfigError(problem);
}

}  // namespace bikesim::config
