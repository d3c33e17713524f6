#include "foxglove_protocol.hpp"

#include <array>
#include <limits>

namespace bikesim::bridge {
namespace {

using nlohmann::json;

void put_le(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));
}

// A JSON number that is a whole number in [0, 2^32): the protocol's ids.
bool as_uint32(const json& v, std::uint32_t& out) {
  if (!v.is_number_integer() && !v.is_number_unsigned()) return false;
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > std::numeric_limits<std::uint32_t>::max()) return false;
    out = static_cast<std::uint32_t>(u);
    return true;
  }
  const auto s = v.get<std::int64_t>();
  if (s < 0 || s > static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) return false;
  out = static_cast<std::uint32_t>(s);
  return true;
}

ClientOp error_op(std::string op, std::string message) {
  ClientOp r;
  r.kind = ClientOp::Kind::kError;
  r.op = std::move(op);
  r.error = std::move(message);
  return r;
}

ClientOp parse_subscribe(const json& msg) {
  const auto it = msg.find("subscriptions");
  if (it == msg.end() || !it->is_array()) {
    return error_op("subscribe", "subscribe: field 'subscriptions' must be an array of {id, channelId}");
  }
  ClientOp r;
  r.kind = ClientOp::Kind::kSubscribe;
  r.op = "subscribe";
  for (const auto& s : *it) {
    Subscription sub;
    if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !as_uint32(s["id"], sub.id) ||
        !as_uint32(s["channelId"], sub.channel_id)) {
      return error_op("subscribe",
                      "subscribe: each subscription must be {id, channelId} with integers in [0, 2^32)");
    }
    r.subscriptions.push_back(sub);
  }
  return r;
}

ClientOp parse_unsubscribe(const json& msg) {
  const auto it = msg.find("subscriptionIds");
  if (it == msg.end() || !it->is_array()) {
    return error_op("unsubscribe", "unsubscribe: field 'subscriptionIds' must be an array of integers");
  }
  ClientOp r;
  r.kind = ClientOp::Kind::kUnsubscribe;
  r.op = "unsubscribe";
  for (const auto& v : *it) {
    std::uint32_t id = 0;
    if (!as_uint32(v, id))
      return error_op("unsubscribe", "unsubscribe: subscription ids must be integers in [0, 2^32)");
    r.subscription_ids.push_back(id);
  }
  return r;
}

// Client ops of the spec that need a capability this read-only server does not declare.
constexpr std::array<std::string_view, 11> kCapabilityOps = {"advertise",
                                                             "unadvertise",
                                                             "getParameters",
                                                             "setParameters",
                                                             "subscribeParameterUpdates",
                                                             "unsubscribeParameterUpdates",
                                                             "subscribeConnectionGraph",
                                                             "unsubscribeConnectionGraph",
                                                             "fetchAsset",
                                                             "callService",
                                                             "serviceCallRequest"};

}  // namespace

std::string server_info_json(std::string_view name, const json& metadata, std::string_view session_id) {
  json j{{"op", "serverInfo"},
         {"name", std::string(name)},
         {"capabilities", json::array({"time"})},
         {"metadata", metadata},
         {"sessionId", std::string(session_id)}};
  return j.dump();
}

std::string advertise_json(const std::vector<ChannelInfo>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "jsonschema"}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status_json(StatusLevel level, std::string_view message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", std::string(message)}}.dump();
}

std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               std::string_view payload, std::size_t headroom) {
  std::string out(headroom, '\0');
  out.reserve(headroom + 13 + payload.size());
  out.push_back(0x01);
  put_le(out, subscription_id, 4);
  put_le(out, timestamp_ns, 8);
  out.append(payload);
  return out;
}

std::string time_frame(std::uint64_t timestamp_ns, std::size_t headroom) {
  std::string out(headroom, '\0');
  out.push_back(0x02);
  put_le(out, timestamp_ns, 8);
  return out;
}

ClientOp parse_client_text(std::string_view text) {
  const json msg = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (msg.is_discarded()) return error_op("", "not a JSON text message (the protocol expects {\"op\": ...})");
  if (!msg.is_object()) return error_op("", "a text message must be a JSON object with an 'op' field");
  const auto op_it = msg.find("op");
  if (op_it == msg.end() || !op_it->is_string())
    return error_op("", "a text message needs a string field 'op'");
  const auto op = op_it->get<std::string>();
  if (op == "subscribe") return parse_subscribe(msg);
  if (op == "unsubscribe") return parse_unsubscribe(msg);
  for (const auto known : kCapabilityOps) {
    if (op == known) {
      ClientOp r;
      r.kind = ClientOp::Kind::kUnsupported;
      r.op = op;
      r.error = "op '" + op +
                "' is not supported: this bridge is read-only and declares only the 'time' capability";
      return r;
    }
  }
  return error_op(op, "unknown op '" + op + "' (this server accepts 'subscribe' and 'unsubscribe')");
}

}  // namespace bikesim::bridge
