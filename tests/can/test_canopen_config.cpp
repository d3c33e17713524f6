// The [rig.can] configuration: defaults from rig-facts.md, range checks naming the key, the tools' TOML
// reader.
#include <doctest/doctest.h>

#include <string>

#include "bikesim/can/can_rig_config.hpp"
#include "bikesim/config/rig_checks.hpp"
#include "bikesim/rig/can_config_file.hpp"

using namespace bikesim;

namespace {
// The message of check_can_rig (a ConfigError), "" when the config is valid.
std::string problem_of(const can::CanRigConfig& c) {
  try {
    config::check_can_rig(c);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return {};
}
}  // namespace

TEST_CASE("defaults are valid and follow the rig facts") {
  const can::CanRigConfig c;
  CHECK(problem_of(c).empty());
  CHECK(c.bitrate_bps == 1'000'000);
  CHECK(c.drive_node_id == 1);
  CHECK(c.sensor_node_id == 2);
  CHECK(c.steer_encoder_counts_per_rev == 152000.0);
  CHECK(c.rear_wheel_counts_per_rev == 1152.0);
  CHECK(c.steer_torque_Nm_per_count == doctest::Approx(43.0 / 2048.0));
  CHECK(c.rated_torque_Nm == 10.78);
}

// A key's own range is the schema's (the loader refuses it, here through the tools' reader); check_can_rig
// has the relations and the "not 0" a range cannot say.
TEST_CASE("invalid values are named with what is allowed") {
  auto expect = [](can::CanRigConfig c, const char* key) {
    const std::string e = problem_of(c);
    CAPTURE(e);
    CHECK(e.find(key) != std::string::npos);
    CHECK(e.find("allowed") != std::string::npos);
  };
  can::CanRigConfig c;
  c.sensor_node_id = 1;
  expect(c, "distinct");
  c = {};
  c.drive_heartbeat_consumer_timeout_ms = 40;  // below the master's 50 ms period
  expect(c, "drive_heartbeat_consumer_timeout_ms");
  c = {};
  c.drive_mode = can::CanRigConfig::DriveMode::kCst;  // a torque mode with a velocity law
  expect(c, "can.drive_mode = \"cst\"");
  c = {};
  c.interface = "";
  expect(c, "can.interface");
  c = {};
  c.steer_torque_Nm_per_count = 0;
  expect(c, "steer_torque_Nm_per_count");
  c = {};
  c.speed_window_cycles = 65;  // beyond the FOAW estimator's buffer
  expect(c, "can.speed_window_cycles = 65");

  auto refused = [](const std::string& line, const char* key_value, const char* range) {
    std::string err;
    CHECK_FALSE(rig::parse_rig_tool_config("[rig.can]\n" + line + "\n", "t.toml", err));
    CAPTURE(err);
    CHECK(err.find(key_value) != std::string::npos);
    CHECK(err.find(range) != std::string::npos);
  };
  refused("drive_node_id = 0", "rig.can.drive_node_id = 0", "[1, 127]");
  refused("steer_encoder_counts_per_rev = 0", "rig.can.steer_encoder_counts_per_rev = 0", "[1, 1000000000]");
  refused("bitrate_bps = 2000000", "rig.can.bitrate_bps = 2000000", "[10000, 1000000]");
  refused("max_steer_rate_degps = 0.5", "rig.can.max_steer_rate_degps = 0.5", "[1, 2000]");
}

TEST_CASE("the tools read [rig.can] and [rig.virtual] through the project's loader") {
  std::string err;
  auto c = rig::parse_rig_tool_config(
      "[rig.can]\ninterface = \"vcan0\"\ndrive_node_id = 5\nstale_cycles_to_fault = 30\n"
      "steer_torque_Nm_per_count = 0.5\nconfigure_sensor_pdo = false\n"
      "[rig.virtual.speed_profile]\nconstant_mps = 3.5\n",
      "t.toml", err);
  REQUIRE_MESSAGE(c, err);
  CHECK(c->can.interface == "vcan0");
  CHECK(c->can.drive_node_id == 5);
  CHECK(c->can.stale_cycles_to_fault == 30);
  CHECK(c->can.steer_torque_Nm_per_count == 0.5);
  CHECK_FALSE(c->can.configure_sensor_pdo);
  CHECK(c->plant.speed_profile.constant_mps == 3.5);
  REQUIRE(rig::parse_rig_tool_config("", "t.toml", err));  // no [rig.can]: defaults
  CHECK_FALSE(rig::parse_rig_tool_config("[rig.can]\nbogus = 1\n", "t.toml", err));
  CHECK(err.find("bogus") != std::string::npos);
  CHECK_FALSE(rig::parse_rig_tool_config("[rig.can]\ndrive_node_id = 300\n", "t.toml", err));
  CHECK(err.find("drive_node_id") != std::string::npos);
  CHECK_FALSE(rig::parse_rig_tool_config("[rig.can]\nsensor_node_id = 1\n", "t.toml", err));
  CHECK(err.find("distinct") != std::string::npos);
  CHECK_FALSE(rig::parse_rig_tool_config("[rig.can\n", "t.toml", err));
  CHECK(err.find("t.toml") != std::string::npos);
  std::string missing;
  CHECK_FALSE(rig::load_can_rig_config("/nonexistent/bikesim.toml", missing));
  CHECK(missing.find("/nonexistent/bikesim.toml") != std::string::npos);
}
