#include "bikesim/rig/can_config_file.hpp"

#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace bikesim::rig {

std::optional<can::CanRigConfig> parse_can_rig_config(const std::string& text, const std::string& source,
                                                      std::string& error) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << source << ": " << e.description() << " (line " << e.source().begin.line << ")";
    error = o.str();
    return std::nullopt;
  }
  can::CanRigConfig c;
  const toml::table* t = root["rig"]["can"].as_table();
  if (!t) return c;
  std::string bad;
  auto num = [&](const char* key, auto& field, double lo, double hi) {
    const toml::node* n = t->get(key);
    if (!n) return;
    double v;
    if (auto i = n->value<std::int64_t>(); i && n->is_integer()) v = static_cast<double>(*i);
    else if (auto d = n->value<double>()) v = *d;
    else { bad = std::string("rig.can.") + key + ": allowed a number"; return; }
    if (!(v >= lo && v <= hi)) {
      std::ostringstream o;
      o << "rig.can." << key << " = " << v << ": allowed " << lo << ".." << hi;
      bad = o.str();
      return;
    }
    field = static_cast<std::remove_reference_t<decltype(field)>>(v);
  };
  auto str = [&](const char* key, std::string& field) {
    if (const toml::node* n = t->get(key)) {
      if (auto s = n->value<std::string>()) field = *s;
      else bad = std::string("rig.can.") + key + ": allowed a string";
    }
  };
  auto boolean = [&](const char* key, bool& field) {
    if (const toml::node* n = t->get(key)) {
      if (auto b = n->value<bool>()) field = *b;
      else bad = std::string("rig.can.") + key + ": allowed true or false";
    }
  };
  const char* known[] = {"interface", "bitrate_bps", "cycle_period_us", "master_node_id", "drive_node_id",
                         "sensor_node_id", "master_heartbeat_period_ms", "drive_heartbeat_consumer_timeout_ms",
                         "node_heartbeat_period_ms", "node_heartbeat_timeout_ms", "sdo_timeout_ms", "boot_timeout_ms",
                         "state_transition_timeout_ms", "disable_timeout_ms", "stale_cycles_to_fault", "drive_mode",
                         "steer_encoder_counts_per_rev", "velocity_units_per_count_per_s", "rated_torque_Nm",
                         "torque_actual_units_per_rated", "steer_angle_zero_counts", "max_steer_rate_radps",
                         "configure_sensor_pdo", "sensor_torque_index", "sensor_torque_sub", "sensor_wheel_count_index",
                         "sensor_wheel_count_sub", "steer_torque_Nm_per_count", "steer_torque_zero_counts",
                         "steer_torque_max_abs_counts", "rear_wheel_counts_per_rev", "rear_wheel_radius_m",
                         "speed_window_cycles", "speed_foaw_error_counts"};
  for (const auto& [k, v] : *t) {
    bool ok = false;
    for (const char* n : known) ok |= k.str() == n;
    if (!ok) {
      error = source + ": unknown key rig.can." + std::string(k.str());
      return std::nullopt;
    }
  }
  str("interface", c.interface);
  num("bitrate_bps", c.bitrate_bps, 0, 1e7);
  num("cycle_period_us", c.cycle_period_us, 0, 1e7);
  num("master_node_id", c.master_node_id, 0, 255);
  num("drive_node_id", c.drive_node_id, 0, 255);
  num("sensor_node_id", c.sensor_node_id, 0, 255);
  num("master_heartbeat_period_ms", c.master_heartbeat_period_ms, 0, 1e9);
  num("drive_heartbeat_consumer_timeout_ms", c.drive_heartbeat_consumer_timeout_ms, 0, 1e9);
  num("node_heartbeat_period_ms", c.node_heartbeat_period_ms, 0, 1e9);
  num("node_heartbeat_timeout_ms", c.node_heartbeat_timeout_ms, 0, 1e9);
  num("sdo_timeout_ms", c.sdo_timeout_ms, 0, 1e9);
  num("boot_timeout_ms", c.boot_timeout_ms, 0, 1e9);
  num("state_transition_timeout_ms", c.state_transition_timeout_ms, 0, 1e9);
  num("disable_timeout_ms", c.disable_timeout_ms, 0, 1e9);
  num("stale_cycles_to_fault", c.stale_cycles_to_fault, 0, 1e9);
  str("drive_mode", c.drive_mode);
  num("steer_encoder_counts_per_rev", c.steer_encoder_counts_per_rev, -1e12, 1e12);
  num("velocity_units_per_count_per_s", c.velocity_units_per_count_per_s, -1e12, 1e12);
  num("rated_torque_Nm", c.rated_torque_Nm, -1e12, 1e12);
  num("torque_actual_units_per_rated", c.torque_actual_units_per_rated, -1e12, 1e12);
  num("steer_angle_zero_counts", c.steer_angle_zero_counts, -2147483648.0, 2147483647.0);
  num("max_steer_rate_radps", c.max_steer_rate_radps, -1e12, 1e12);
  boolean("configure_sensor_pdo", c.configure_sensor_pdo);
  num("sensor_torque_index", c.sensor_torque_index, 0, 0xFFFF);
  num("sensor_torque_sub", c.sensor_torque_sub, 0, 0xFF);
  num("sensor_wheel_count_index", c.sensor_wheel_count_index, 0, 0xFFFF);
  num("sensor_wheel_count_sub", c.sensor_wheel_count_sub, 0, 0xFF);
  num("steer_torque_Nm_per_count", c.steer_torque_Nm_per_count, -1e12, 1e12);
  num("steer_torque_zero_counts", c.steer_torque_zero_counts, -2147483648.0, 2147483647.0);
  num("steer_torque_max_abs_counts", c.steer_torque_max_abs_counts, -2147483648.0, 2147483647.0);
  num("rear_wheel_counts_per_rev", c.rear_wheel_counts_per_rev, -1e12, 1e12);
  num("rear_wheel_radius_m", c.rear_wheel_radius_m, -1e12, 1e12);
  num("speed_window_cycles", c.speed_window_cycles, 0, 1e9);
  num("speed_foaw_error_counts", c.speed_foaw_error_counts, -1e12, 1e12);
  if (!bad.empty()) {
    error = source + ": " + bad;
    return std::nullopt;
  }
  if (std::string v = can::validate_can_rig_config(c); !v.empty()) {
    error = source + ": rig." + v;
    return std::nullopt;
  }
  return c;
}

std::optional<can::CanRigConfig> load_can_rig_config(const std::string& path, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open the config file";
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_can_rig_config(ss.str(), path, error);
}

}  // namespace bikesim::rig
