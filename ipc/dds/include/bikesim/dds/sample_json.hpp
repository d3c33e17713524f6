#pragma once
// The JSON objects of a Pose and of a Status sample (field meanings in idl/bikesim_types.idl), shared by
// bikesimctl's --json output and bikesim-bridge's payloads: one key per field, named as the field. rig_id is
// the caller's: the sample's own (rig_id_of) or, in the bridge, the one it was told to use.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "bikesim/dds/types.hpp"

namespace bikesim::dds {

// X(type, name): the fields of a Pose after rig_id, as their JSON values' C++ type (sample_json.cpp checks
// it against the generated accessors). pose_json writes them; the bridge's JSON Schema lists them.
#define BIKESIM_POSE_JSON_FIELDS(X) \
  X(std::uint64_t, stamp_ns)        \
  X(std::uint64_t, cycle)           \
  X(double, x_m)                    \
  X(double, y_m)                    \
  X(double, pitch_rad)              \
  X(double, yaw_rad)                \
  X(double, roll_rad)               \
  X(double, steer_rad)              \
  X(double, rear_wheel_angle_rad)   \
  X(double, speed_mps)

// X(type, name): the fields of a Status after rig_id but the wake latency percentiles (below), as above;
// the strings are fixed-size in the sample.
#define BIKESIM_STATUS_JSON_FIELDS(X) \
  X(std::uint64_t, stamp_ns)          \
  X(std::uint8_t, state)              \
  X(std::string, state_name)          \
  X(std::uint64_t, fault_code)        \
  X(std::string, fault_text)          \
  X(double, speed_mps)                \
  X(std::uint64_t, cycles)            \
  X(std::uint64_t, overruns)          \
  X(double, uptime_s)

// X(type, name): the wake latency percentiles of a Status (NaN before the loop's first cycle: JSON null),
// which bikesimctl nests ({"wake_latency_us": {p50, p99, max}}) and the bridge sends flat under these names.
#define BIKESIM_STATUS_WAKE_LATENCY_FIELDS(X) \
  X(double, wake_latency_p50_us)              \
  X(double, wake_latency_p99_us)              \
  X(double, wake_latency_max_us)

[[nodiscard]] nlohmann::json pose_json(const std::string& rig_id, const Pose& pose);

// Every Status field but the wake latency percentiles.
[[nodiscard]] nlohmann::json status_json_without_latency(const std::string& rig_id, const Status& status);

}  // namespace bikesim::dds
