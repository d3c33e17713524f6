#pragma once
// The JSON objects of a Pose and of a Status sample (field meanings in idl/bikesim_types.idl), shared by
// bikesimctl's --json output and bikesim-bridge's payloads: one key per field, named as the field. rig_id is
// the caller's: the sample's own (rig_id_of) or, in the bridge, the one it was told to use.
#include <nlohmann/json.hpp>
#include <string>

#include "bikesim/dds/types.hpp"

namespace bikesim::dds {

[[nodiscard]] nlohmann::json pose_json(const std::string& rig_id, const Pose& pose);

// Every Status field but the wake latency percentiles, which bikesimctl nests ({"wake_latency_us": {p50, p99,
// max}}) and the bridge's schema keeps flat (wake_latency_p50_us, ...).
[[nodiscard]] nlohmann::json status_json_without_latency(const std::string& rig_id, const Status& status);

}  // namespace bikesim::dds
