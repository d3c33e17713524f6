#include <cmath>
#include <cstdio>

#include "bikesim/config/choice_names.hpp"
#include "bikesim/config/rig_checks.hpp"
#include "bikesim/core/foaw_estimator.hpp"

namespace bikesim::config {
namespace {
using core::kMaxFoawWindow;

std::string range_error(const char* key, double value, const char* allowed) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "can.%s = %g: allowed %s", key, value, allowed);
  return buf;
}
// Each check below returns its first problem as a message, "" when none. The ranges of single keys are the
// schema's (config/src/schema_can_rig.cpp); these are what a range cannot say.

// The interface name (a string: the schema has no range for it; SocketCAN copies it into a 16-byte ifr_name)
// and the three node ids, which must differ.
std::string bus_problem(const CanRigConfig& c) {
  if (c.interface.empty() || c.interface.size() >= 16) {
    return "can.interface = \"" + c.interface + "\": allowed a SocketCAN interface name of 1..15 characters";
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

// The heartbeat relations: each consumer's timeout above its producer's period.
std::string timing_problem(const CanRigConfig& c) {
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

// The drive mode against the haptic law, and the torque sensor's scale, which may have either sign but not 0.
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
  if (!std::isfinite(c.steer_torque_Nm_per_count) || c.steer_torque_Nm_per_count == 0.0) {
    return range_error("steer_torque_Nm_per_count", c.steer_torque_Nm_per_count, "a finite value != 0");
  }
  return {};
}

// The FOAW window against the estimator's buffer (an implementation limit; the estimator would clamp it).
std::string speed_problem(const CanRigConfig& c) {
  if (c.speed_window_cycles > kMaxFoawWindow) {
    const std::string allowed =
        "at most " + std::to_string(kMaxFoawWindow) + " (the FOAW estimator's buffer)";
    return range_error("speed_window_cycles", c.speed_window_cycles, allowed.c_str());
  }
  return {};
}

std::string can_rig_problem(const CanRigConfig& c) {
  for (auto check : {bus_problem, timing_problem, drive_problem, speed_problem}) {
    if (std::string problem = check(c); !problem.empty()) return problem;
  }
  return {};
}

}  // namespace

void check_can_rig(const CanRigConfig& c) {
  if (std::string problem = can_rig_problem(c); !problem.empty()) throw ConfigError(problem);
}

}  // namespace bikesim::config
