// The bridge's protocol pieces without sockets: Foxglove v1 messages, client ops, frames, schemas vs
// payloads, and the slow-client queue.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "channels.hpp"
#include "client_queue.hpp"
#include "foxglove_protocol.hpp"
#include "hub.hpp"

using namespace bikesim::bridge;
using nlohmann::json;

namespace {
std::uint64_t le(const std::string& s, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}

// Every property of the schema is in the payload with the declared JSON type, and nothing else is.
void check_against_schema(const std::string& schema_text, const json& payload) {
  const auto schema = json::parse(schema_text);
  CHECK(schema["type"] == "object");
  for (const auto& name : schema["required"]) CHECK_MESSAGE(payload.contains(name), name);
  for (const auto& [name, value] : payload.items()) {
    REQUIRE_MESSAGE(schema["properties"].contains(name), name);
    const auto& type = schema["properties"][name]["type"];
    const bool is_number = type == "number" || (type.is_array() && type[0] == "number");
    if (is_number) CHECK_MESSAGE((value.is_number() || value.is_null()), name);
    if (type == "integer") CHECK_MESSAGE((value.is_number_integer() || value.is_number_unsigned()), name);
    if (type == "string") CHECK_MESSAGE(value.is_string(), name);
  }
}
}  // namespace

TEST_CASE("serverInfo and advertise follow the spec") {
  const auto info = json::parse(server_info_json("bikesim-bridge", {{"source", "ring"}}, "123"));
  CHECK(info["op"] == "serverInfo");
  CHECK(info["capabilities"] == json::array({"time"}));
  CHECK(info["metadata"]["source"] == "ring");
  const auto adv = json::parse(advertise_json(channel_table(true)));
  CHECK(adv["op"] == "advertise");
  REQUIRE(adv["channels"].size() == 3);
  for (const auto& c : adv["channels"]) {
    CHECK(c["encoding"] == "json");
    CHECK(c["schemaEncoding"] == "jsonschema");
    CHECK(json::parse(c["schema"].get<std::string>())["type"] == "object");
  }
  CHECK(json::parse(advertise_json(channel_table(false)))["channels"].size() == 2);
}

TEST_CASE("messageData and time frames are little-endian with the given timestamp") {
  const auto f = message_data_frame(7, 0x0102030405060708ull, "{}", 16);
  REQUIRE(f.size() == 16 + 1 + 4 + 8 + 2);
  CHECK(f[16] == 0x01);
  CHECK(le(f, 17, 4) == 7);
  CHECK(le(f, 21, 8) == 0x0102030405060708ull);
  CHECK(f.substr(29) == "{}");
  const auto t = time_frame(42, 0);
  CHECK(t.size() == 9);
  CHECK(t[0] == 0x02);
  CHECK(le(t, 1, 8) == 42);
}

TEST_CASE("client ops: subscribe, unsubscribe, and every kind of bad input") {
  const auto s = parse_client_text(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":1}]})");
  REQUIRE(s.kind == ClientOp::Kind::kSubscribe);
  REQUIRE(s.subscriptions.size() == 2);
  CHECK(s.subscriptions[0].channel_id == 3);
  const auto u = parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  REQUIRE(u.kind == ClientOp::Kind::kUnsubscribe);
  CHECK(u.subscription_ids == std::vector<std::uint32_t>{0, 1});

  CHECK(parse_client_text("not json").kind == ClientOp::Kind::kError);
  CHECK(parse_client_text("[1,2]").kind == ClientOp::Kind::kError);
  CHECK(parse_client_text(R"({"op":5})").kind == ClientOp::Kind::kError);
  const auto unknown = parse_client_text(R"({"op":"fly"})");
  CHECK(unknown.kind == ClientOp::Kind::kError);
  CHECK(unknown.error.find("unknown op 'fly'") != std::string::npos);
  CHECK(parse_client_text(R"({"op":"setParameters","parameters":[]})").kind == ClientOp::Kind::kUnsupported);
  CHECK(parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})").kind ==
        ClientOp::Kind::kError);
  CHECK(parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":1}]})").kind == ClientOp::Kind::kError);
  CHECK(parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})").kind ==
        ClientOp::Kind::kError);
  const auto no_list = parse_client_text(R"({"op":"unsubscribe","subscriptionIds":"all"})");
  CHECK(no_list.kind == ClientOp::Kind::kError);
  CHECK(no_list.op == "unsubscribe");
  CHECK(no_list.error == "unsubscribe: field 'subscriptionIds' must be an array of integers");
  const auto no_subscriptions = parse_client_text(R"({"op":"subscribe"})");
  CHECK(no_subscriptions.kind == ClientOp::Kind::kError);
  CHECK(no_subscriptions.op == "subscribe");
  CHECK(no_subscriptions.error == "subscribe: field 'subscriptions' must be an array of {id, channelId}");
  CHECK(u.op == "unsubscribe");
  CHECK(s.op == "subscribe");
}

TEST_CASE("payloads match their channel's schema") {
  const auto channels = channel_table(true);
  bikesim::Pose pose;
  pose.stamp_ns(5);
  pose.roll_rad(0.1);
  check_against_schema(channels[0].schema, json::parse(pose_payload("rig-a", pose)));
  bikesim::Status status;
  status.state_name("RUNNING");
  const auto st = add_link_fields(status_payload("rig-a", status, "ring"), 3, 10, 2);
  const auto sj = json::parse(st);
  check_against_schema(channels[1].schema, sj);
  CHECK(sj["bridge_dropped_messages"] == 3);
  bikesim::core::CycleRecord record;
  record.phi_rad = 0.2;
  const auto cj = json::parse(cycle_payload("rig-a", record));
  check_against_schema(channels[2].schema, cj);
  CHECK(cj["phi_rad"] == 0.2);
}

TEST_CASE("a slow client's queue drops its oldest data frames, counts them, and keeps control frames") {
  ClientQueue q(4);
  CHECK(q.push({"control", false, false}));
  for (int i = 0; i < 10; ++i) CHECK(q.push({"data" + std::to_string(i), true, true}));
  CHECK(q.size() == 4);
  CHECK(q.dropped() == 7);
  CHECK(q.front().bytes == "control");
  q.pop();
  CHECK(q.front().bytes == "data7");
  ClientQueue full(2);
  CHECK(full.push({"c1", false, false}));
  CHECK(full.push({"c2", false, false}));
  CHECK_FALSE(full.push({"c3", false, false}));  // a client that reads nothing at all
  CHECK(full.push({"d", true, true}));           // a data frame is dropped and counted instead
  CHECK(full.dropped() == 1);
}

TEST_CASE("the hub never blocks a source: a full inbox drops the oldest sample and counts it") {
  Hub hub(3);
  int wakes = 0;
  hub.set_wake([&] { ++wakes; });
  for (std::uint64_t i = 1; i <= 5; ++i) hub.push({ChannelId::kPose, i, "{}"});
  CHECK(hub.dropped() == 2);
  CHECK(wakes == 1);  // woken once, when the inbox became non-empty
  std::deque<Sample> out;
  hub.drain(out);
  REQUIRE(out.size() == 3);
  CHECK(out.front().stamp_ns == 3);
  CHECK(hub.newest_stamp_ns() == 5);
}
