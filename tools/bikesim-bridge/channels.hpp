#pragma once
// The bridge's channels: topic, JSON Schema, and the JSON payload of each sample.
//   bikesim/pose   (1) one Pose sample per message (120 Hz from the daemon), with its rig_id
//   bikesim/status (2) the daemon's Status (about 10 Hz), plus the bridge's link figures for the receiving
//   client bikesim/cycle  (3) every field of the 1 kHz cycle record, decimated (ring source only)
#include <cstdint>
#include <string>
#include <vector>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/dds/types.hpp"
#include "foxglove_protocol.hpp"

namespace bikesim::bridge {

enum class ChannelId : std::uint32_t { kPose = 1, kStatus = 2, kCycle = 3 };

inline constexpr const char* kPoseChannel = "bikesim/pose";
inline constexpr const char* kStatusChannel = "bikesim/status";
inline constexpr const char* kCycleChannel = "bikesim/cycle";

// The advertised channels (the cycle channel only when the source has cycle records).
[[nodiscard]] std::vector<ChannelInfo> channel_table(bool with_cycle);

[[nodiscard]] std::string pose_payload(const std::string& rig_id, const bikesim::Pose& pose);
// Ends with '}' so that add_link_fields() can append the per-client fields.
[[nodiscard]] std::string status_payload(const std::string& rig_id, const bikesim::Status& status,
                                         const std::string& source);
[[nodiscard]] std::string cycle_payload(const std::string& rig_id, const core::CycleRecord& record);

// Per-client link figures appended to a status payload: what the bridge dropped for this client, how many
// clients.
[[nodiscard]] std::string add_link_fields(const std::string& status_payload, std::uint64_t dropped_messages,
                                          std::uint64_t sent_messages, std::size_t clients);

}  // namespace bikesim::bridge
