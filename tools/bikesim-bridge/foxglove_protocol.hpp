#pragma once
// The Foxglove WebSocket protocol v1 (subprotocol "foxglove.websocket.v1"), the parts a read-only server
// needs: serverInfo, status, advertise (JSON text frames), messageData and time (binary frames,
// little-endian), and the parsing of what a client may send (subscribe, unsubscribe; everything else is
// answered with an error status).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace bikesim::bridge {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

struct ChannelInfo {
  std::uint32_t id = 0;
  std::string topic;
  std::string schema_name;
  std::string schema;  // a JSON Schema document, serialized (schemaEncoding "jsonschema")
};

[[nodiscard]] std::string server_info_json(std::string_view name, const nlohmann::json& metadata,
                                           std::string_view session_id);
[[nodiscard]] std::string advertise_json(const std::vector<ChannelInfo>& channels);
[[nodiscard]] std::string status_json(StatusLevel level, std::string_view message);

// Binary frames: opcode 0x01 | uint32 subscription id | uint64 timestamp ns | payload; opcode 0x02 | uint64
// ns. `headroom` bytes are reserved in front (libwebsockets' LWS_PRE); the frame starts at data() + headroom.
[[nodiscard]] std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                                             std::string_view payload, std::size_t headroom);
[[nodiscard]] std::string time_frame(std::uint64_t timestamp_ns, std::size_t headroom);

struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel_id = 0;
};

// One parsed client text message. kind kError carries `error` (ready for a status message).
struct ClientOp {
  enum class Kind { kSubscribe, kUnsubscribe, kUnsupported, kError } kind = Kind::kError;
  std::vector<Subscription> subscriptions;      // kSubscribe
  std::vector<std::uint32_t> subscription_ids;  // kUnsubscribe
  std::string op;                               // the "op" field as sent
  std::string error;
};

[[nodiscard]] ClientOp parse_client_text(std::string_view text);

}  // namespace bikesim::bridge
