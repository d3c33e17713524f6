#pragma once
// The tables of the schema, one function per TOML table (schema_daemon.cpp, schema_virtual_rig.cpp,
// schema_can_rig.cpp).
#include <span>

#include "bikesim/config/schema.hpp"

namespace bikesim::config::schema_detail {

std::span<const Key> top_keys();
std::span<const Key> loop_keys();
std::span<const Key> safety_keys();
std::span<const Key> simulator_keys();
std::span<const Key> run_keys();
std::span<const Key> ipc_keys();
std::span<const Key> dds_keys();
std::span<const Key> log_keys();
std::span<const Key> rig_keys();
std::span<const Key> virtual_rig_keys();
std::span<const Key> steering_keys();
std::span<const Key> drive_keys();
std::span<const Key> torque_sensor_keys();
std::span<const Key> steer_encoder_keys();
std::span<const Key> rear_wheel_keys();
std::span<const Key> speed_profile_keys();
std::span<const Key> rider_keys();
std::span<const Key> can_rig_keys();

}  // namespace bikesim::config::schema_detail
