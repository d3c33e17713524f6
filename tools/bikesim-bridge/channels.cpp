#include "channels.hpp"

#include <nlohmann/json.hpp>
#include <type_traits>

#include "bikesim/dds/sample_json.hpp"

namespace bikesim::bridge {
namespace {

using nlohmann::json;

json number() { return {{"type", "number"}}; }
json number_or_null() { return {{"type", json::array({"number", "null"})}}; }
json integer() { return {{"type", "integer"}, {"minimum", 0}}; }
json string() { return {{"type", "string"}}; }

std::string object_schema(const std::string& title, const json& properties) {
  json required = json::array();
  for (const auto& [name, _] : properties.items()) required.push_back(name);
  return json{{"$schema", "http://json-schema.org/draft-07/schema#"},
              {"title", title},
              {"type", "object"},
              {"properties", properties},
              {"required", required}}
      .dump();
}

// A field list's C++ type as its JSON Schema type.
template <typename T>
json schema_of() {
  if constexpr (std::is_same_v<T, double>) return number();
  if constexpr (std::is_same_v<T, std::string>) return string();
  return integer();
}

// The sample's fields from the lists pose_json / status_json_without_latency write (sample_json.hpp).
#define BIKESIM_SAMPLE_SCHEMA_FIELD(type, name) properties[#name] = schema_of<type>();

std::string pose_schema() {
  json properties{{"rig_id", string()}};
  BIKESIM_POSE_JSON_FIELDS(BIKESIM_SAMPLE_SCHEMA_FIELD)
  return object_schema("bikesim.Pose", properties);
}

// status_payload's fields, then add_link_fields'.
std::string status_schema() {
  json properties{{"rig_id", string()}, {"source", string()}};
  BIKESIM_STATUS_JSON_FIELDS(BIKESIM_SAMPLE_SCHEMA_FIELD)
#define BIKESIM_LATENCY_SCHEMA_FIELD(type, name) properties[#name] = number_or_null();
  BIKESIM_STATUS_WAKE_LATENCY_FIELDS(BIKESIM_LATENCY_SCHEMA_FIELD)
#undef BIKESIM_LATENCY_SCHEMA_FIELD
  properties.update({{"bridge_dropped_messages", integer()},
                     {"bridge_sent_messages", integer()},
                     {"bridge_clients", integer()}});
  return object_schema("bikesim.Status", properties);
}

#undef BIKESIM_SAMPLE_SCHEMA_FIELD

std::string cycle_schema() {
  json properties{{"rig_id", string()}};
#define BIKESIM_SCHEMA_FIELD(type, name, column) \
  properties[column] = std::is_same_v<type, double> ? number_or_null() : integer();
  BIKESIM_CYCLE_RECORD_FIELDS(BIKESIM_SCHEMA_FIELD)
#undef BIKESIM_SCHEMA_FIELD
  return object_schema("bikesim.CycleRecord", properties);
}

}  // namespace

std::vector<ChannelInfo> channel_table(bool with_cycle) {
  std::vector<ChannelInfo> channels{
      {static_cast<std::uint32_t>(ChannelId::kPose), kPoseChannel, "bikesim.Pose", pose_schema()},
      {static_cast<std::uint32_t>(ChannelId::kStatus), kStatusChannel, "bikesim.Status", status_schema()}};
  if (with_cycle) {
    channels.push_back({static_cast<std::uint32_t>(ChannelId::kCycle), kCycleChannel, "bikesim.CycleRecord",
                        cycle_schema()});
  }
  return channels;
}

std::string pose_payload(const std::string& rig_id, const bikesim::Pose& p) {
  return dds::pose_json(rig_id, p).dump();
}

std::string status_payload(const std::string& rig_id, const bikesim::Status& s, const std::string& source) {
  auto j = dds::status_json_without_latency(rig_id, s);
#define BIKESIM_LATENCY_PAYLOAD_FIELD(type, name) j[#name] = s.name();
  BIKESIM_STATUS_WAKE_LATENCY_FIELDS(BIKESIM_LATENCY_PAYLOAD_FIELD)
#undef BIKESIM_LATENCY_PAYLOAD_FIELD
  j["source"] = source;
  return j.dump();
}

std::string cycle_payload(const std::string& rig_id, const core::CycleRecord& r) {
  json j{{"rig_id", rig_id}};
#define BIKESIM_PAYLOAD_FIELD(type, name, column) j[column] = r.name;
  BIKESIM_CYCLE_RECORD_FIELDS(BIKESIM_PAYLOAD_FIELD)
#undef BIKESIM_PAYLOAD_FIELD
  return j.dump();
}

std::string add_link_fields(const std::string& status, std::uint64_t dropped, std::uint64_t sent,
                            std::size_t clients) {
  if (status.empty() || status.back() != '}') return status;
  std::string out = status.substr(0, status.size() - 1);
  out += ",\"bridge_dropped_messages\":" + std::to_string(dropped) +
         ",\"bridge_sent_messages\":" + std::to_string(sent) +
         ",\"bridge_clients\":" + std::to_string(clients) + "}";
  return out;
}

}  // namespace bikesim::bridge
