#include "channels.hpp"

#include <nlohmann/json.hpp>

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

std::string pose_schema() {
  return object_schema("bikesim.Pose", {{"rig_id", string()},
                                        {"stamp_ns", integer()},
                                        {"cycle", integer()},
                                        {"x_m", number()},
                                        {"y_m", number()},
                                        {"pitch_rad", number()},
                                        {"yaw_rad", number()},
                                        {"roll_rad", number()},
                                        {"steer_rad", number()},
                                        {"rear_wheel_angle_rad", number()},
                                        {"speed_mps", number()}});
}

std::string status_schema() {
  return object_schema("bikesim.Status", {{"rig_id", string()},
                                          {"stamp_ns", integer()},
                                          {"state", integer()},
                                          {"state_name", string()},
                                          {"fault_code", integer()},
                                          {"fault_text", string()},
                                          {"speed_mps", number()},
                                          {"cycles", integer()},
                                          {"overruns", integer()},
                                          {"wake_latency_p50_us", number_or_null()},
                                          {"wake_latency_p99_us", number_or_null()},
                                          {"wake_latency_max_us", number_or_null()},
                                          {"uptime_s", number()},
                                          {"source", string()},
                                          {"bridge_dropped_messages", integer()},
                                          {"bridge_sent_messages", integer()},
                                          {"bridge_clients", integer()}});
}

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
  j.update({{"wake_latency_p50_us", s.wake_latency_p50_us()},
            {"wake_latency_p99_us", s.wake_latency_p99_us()},
            {"wake_latency_max_us", s.wake_latency_max_us()},
            {"source", source}});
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
