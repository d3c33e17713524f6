// Control protocol and server: validation with named fields and ranges, errors keep the connection, commands
// reach the SPSC queue with increasing seq numbers, overlong lines, several clients, SO_PEERCRED, stale
// socket files.
#include <doctest/doctest.h>
#include <grp.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cmath>

#include "bikesim/core/units.hpp"
#include "bikesim/ipc/control_client.hpp"
#include "bikesim/ipc/control_server.hpp"
#include "control_test_support.hpp"
#include "ring_test_support.hpp"

using bikesim::core::kPi;

using namespace bikesim;
using namespace bikesim::ipc;
using namespace bikesim::ipc::test;  // parse, error_of, contains (control_test_support.hpp)
using nlohmann::json;

namespace {

ControlServerOptions options_for(const std::string& path) {
  ControlServerOptions o;
  o.socket_path = path;
  return o;
}

struct ServerFixture {
  std::string path = ipc::test::unique_socket_path("ctl");
  CommandQueue queue;
  int shutdowns = 0;
  ControlServer server;
  ServerFixture()
      : server(
            options_for(path), queue,
            [] {
              return json{{"state", "RUNNING"}, {"speed_mps", 4.0}};
            },
            [this] { ++shutdowns; }) {
    spdlog::set_level(spdlog::level::warn);
  }
  ~ServerFixture() {
    server.stop();
    unlink(path.c_str());
  }
};

}  // namespace

TEST_CASE("parse: every command in its valid form") {
  auto s = parse(R"({"cmd":"set_speed","speed_mps":4.5})");
  REQUIRE(s.ok());
  CHECK(s->command.kind == CommandKind::kSetSpeed);
  CHECK(s->command.speed_mps == 4.5);
  CHECK(parse(R"({"cmd":"status"})")->is_status);
  CHECK(parse(R"({"cmd":"pause"})")->command.kind == CommandKind::kPause);
  CHECK(parse(R"({"cmd":"resume"})")->command.kind == CommandKind::kResume);
  CHECK(parse(R"({"cmd":"clear_fault"})")->command.kind == CommandKind::kClearFault);
  CHECK(parse(R"({"cmd":"shutdown"})")->command.kind == CommandKind::kShutdown);
  auto reset = parse(R"({"cmd":"reset"})");
  REQUIRE(reset.ok());
  CHECK(reset->command.kind == CommandKind::kReset);
  CHECK_FALSE(reset->command.has_x0);
  auto reset_x0 = parse(R"({"cmd":"reset","x0_deg":[22.72,13.15,29.94,42.86]})");
  REQUIRE(reset_x0.ok());
  CHECK(reset_x0->command.has_x0);
  CHECK(reset_x0->command.x0[0] == doctest::Approx(22.72 * kPi / 180.0));
  CHECK(reset_x0->command.x0[3] == doctest::Approx(42.86 * kPi / 180.0));
  auto p = parse(R"({"cmd":"perturb","kind":"steer","amplitude_Nm":-2,"duration_s":0.5})");
  REQUIRE(p.ok());
  CHECK(p->command.kind == CommandKind::kPerturb);
  CHECK(p->command.perturb_axis == PerturbAxis::kSteer);
  CHECK(p->command.amplitude_Nm == -2.0);
  CHECK(p->command.duration_s == 0.5);
  CHECK(parse("{\"cmd\":\"pause\"}\r").ok());  // CRLF clients
}

TEST_CASE("parse: errors name the field and the allowed range") {
  CHECK(contains(error_of("{nope"), "malformed JSON"));
  CHECK(contains(error_of(""), "malformed JSON"));
  CHECK(contains(error_of("[1,2]"), "JSON object"));
  CHECK(contains(error_of(R"({"speed_mps":3})"), "\"cmd\""));
  CHECK(contains(error_of(R"({"cmd":"fly"})"), "unknown command \"fly\""));
  CHECK(contains(error_of(R"({"cmd":"set_speed"})"), "needs \"speed_mps\""));
  CHECK(contains(error_of(R"({"cmd":"set_speed","speed_mps":"fast"})"),
                 "\"speed_mps\" must be a number in [0, 10]"));
  CHECK(contains(error_of(R"({"cmd":"set_speed","speed_mps":11})"),
                 "\"speed_mps\" = 11 is out of range [0, 10]"));
  CHECK(contains(error_of(R"({"cmd":"set_speed","speed_mps":-1})"), "out of range [0, 10]"));
  CHECK(contains(error_of(R"({"cmd":"set_speed","speed_mps":4,"extra":1})"), "unknown field \"extra\""));
  CHECK(contains(error_of(R"({"cmd":"pause","now":true})"), "unknown field \"now\""));
  CHECK(contains(error_of(R"({"cmd":"reset","x0_deg":[1,2,3]})"), "array of 4 numbers"));
  CHECK(contains(error_of(R"({"cmd":"reset","x0_deg":[1,2,3,"x"]})"), "array of 4 numbers"));
  CHECK(contains(error_of(R"({"cmd":"reset","x0_deg":[50,0,0,0]})"), "phi_deg"));
  CHECK(contains(error_of(R"({"cmd":"reset","x0_deg":[0,0,0,500]})"), "[-180, 180]"));
  CHECK(contains(error_of(R"({"cmd":"perturb","amplitude_Nm":1,"duration_s":1})"), "\"kind\""));
  CHECK(contains(error_of(R"({"cmd":"perturb","kind":"yaw","amplitude_Nm":1,"duration_s":1})"), "\"roll\""));
  CHECK(contains(error_of(R"({"cmd":"perturb","kind":"roll","amplitude_Nm":51,"duration_s":1})"),
                 "\"amplitude_Nm\" = 51 is out of range [-50, 50]"));
  CHECK(contains(error_of(R"({"cmd":"perturb","kind":"steer","amplitude_Nm":11,"duration_s":1})"),
                 "[-10, 10]"));
  CHECK(contains(error_of(R"({"cmd":"perturb","kind":"roll","amplitude_Nm":1,"duration_s":0})"), "> 0"));
  CHECK(contains(error_of(R"({"cmd":"perturb","kind":"roll","amplitude_Nm":1,"duration_s":3})"), "[0, 2]"));
  CHECK(contains(error_of(std::string(5000, ' ')), "limit is 4096"));
}

TEST_CASE("parse: limits come from the caller") {
  ControlLimits limits;
  limits.max_speed_mps = 3.0;
  auto r = parse_control_request(R"({"cmd":"set_speed","speed_mps":4})", limits);
  REQUIRE_FALSE(r.ok());
  CHECK(contains(r.error().message, "[0, 3]"));
}

TEST_CASE("command_to_json round-trips through the parser") {
  ControlCommand c;
  c.kind = CommandKind::kReset;
  c.has_x0 = true;
  c.x0[0] = 0.1;
  c.x0[2] = -0.3;
  auto back = parse(command_to_json(c).dump());
  REQUIRE(back.ok());
  CHECK(back->command.x0[0] == doctest::Approx(0.1));
  CHECK(back->command.x0[2] == doctest::Approx(-0.3));
}

TEST_CASE("command_to_json writes x0 in the degrees a person wrote, which convert back to the same radians") {
  ControlCommand c;
  c.kind = CommandKind::kReset;
  c.has_x0 = true;
  // 30 and 15 deg in radians: rad / (pi / 180) alone gives 29.999999999999996 and 14.999999999999998.
  const double degrees[4] = {30.0, -15.0, 0.1, 1.0 / 3.0};
  for (int i = 0; i < 4; ++i) c.x0[i] = degrees[i] * bikesim::core::kRadPerDeg;
  const nlohmann::json j = command_to_json(c);
  CHECK(j["x0_deg"][0].get<double>() == 30.0);
  CHECK(j["x0_deg"][1].get<double>() == -15.0);
  CHECK(j["x0_deg"][2].get<double>() == 0.1);
  ControlLimits limits;
  limits.max_reset_angle_deg = 30.0;  // the angle at the limit is still allowed
  auto back = parse_control_request(j.dump(), limits);
  REQUIRE(back.ok());
  for (int i = 0; i < 4; ++i) CHECK(back->command.x0[i] == c.x0[i]);  // exactly: 1/3 deg has no short form
}

TEST_CASE("latency percentiles from the histogram") {
  core::LoopCounters c;
  CHECK(latency_percentile_us(c, 0.5) == 0.0);
  c.latency_histogram_us[10] = 98;  // [10, 11) us
  c.latency_histogram_us[50] = 1;
  c.latency_histogram_us[200] = 1;
  CHECK(latency_sample_count(c) == 100);
  CHECK(latency_percentile_us(c, 0.5) == 11.0);
  CHECK(latency_percentile_us(c, 0.99) == 51.0);
  CHECK(latency_percentile_us(c, 1.0) == 201.0);
}

TEST_CASE("status_json names state, speed, angles in degrees and loop statistics") {
  core::CycleRecord r;
  r.state = 3;
  r.v_mps = 5.0;
  r.phi_rad = kPi / 180.0;
  r.cycle = 1234;
  core::LoopCounters c;
  c.cycles = 1235;
  c.overruns = 2;
  c.max_latency_ns = 80'000;
  c.start_realtime_ns = 1'000'000'000;
  c.latency_histogram_us[5] = 10;
  StatusContext ctx;
  ctx.has_sample = true;
  ctx.now_realtime_ns = 3'500'000'000;
  const json j = status_json(r, c, ctx);
  CHECK(j["state"] == "RUNNING");
  CHECK(j["speed_mps"] == 5.0);
  CHECK(j["roll_deg"].get<double>() == doctest::Approx(1.0));
  CHECK(j["loop"]["cycles"] == 1235);
  CHECK(j["loop"]["overruns"] == 2);
  CHECK(j["loop"]["latency_us"]["p50"] == 6.0);
  CHECK(j["loop"]["latency_us"]["max"] == 80.0);
  CHECK(j["loop"]["uptime_s"].get<double>() == doctest::Approx(2.5));
  ctx.has_sample = false;
  CHECK(status_json(r, c, ctx)["state"] == "NO DATA");
}

TEST_CASE("server: commands reach the queue with increasing seq, status is answered, shutdown calls back") {
  ServerFixture f;
  REQUIRE(f.server.start().ok());
  auto client = ControlClient::connect(f.path);
  REQUIRE_MESSAGE(client.ok(), (client.ok() ? "" : client.error().message));
  auto a = client->request(json{{"cmd", "set_speed"}, {"speed_mps", 3.5}});
  REQUIRE(a.ok());
  CHECK(a.value()["ok"] == true);
  CHECK(a.value()["seq"] == 1);
  auto b =
      client->request(json{{"cmd", "perturb"}, {"kind", "roll"}, {"amplitude_Nm", 20}, {"duration_s", 0.1}});
  REQUIRE(b.ok());
  CHECK(b.value()["seq"] == 2);
  auto st = client->request(json{{"cmd", "status"}});
  REQUIRE(st.ok());
  CHECK(st.value()["ok"] == true);
  CHECK(st.value()["state"] == "RUNNING");
  auto sd = client->request(json{{"cmd", "shutdown"}});
  REQUIRE(sd.ok());
  CHECK(sd.value()["seq"] == 3);
  CHECK(f.shutdowns == 1);
  ControlCommand c;
  REQUIRE(f.queue.try_pop(c));
  CHECK(c.kind == CommandKind::kSetSpeed);
  CHECK(c.seq == 1);
  CHECK(c.speed_mps == 3.5);
  REQUIRE(f.queue.try_pop(c));
  CHECK(c.kind == CommandKind::kPerturb);
  CHECK(c.seq == 2);
  REQUIRE(f.queue.try_pop(c));
  CHECK(c.kind == CommandKind::kShutdown);
  CHECK_FALSE(f.queue.try_pop(c));  // status is not queued
  CHECK(f.server.last_seq() == 3);
}

TEST_CASE(
    "server: malformed, unknown, out of range and overlong lines get errors and the connection stays "
    "usable") {
  ServerFixture f;
  REQUIRE(f.server.start().ok());
  auto client = ControlClient::connect(f.path);
  REQUIRE(client.ok());
  auto expect_error = [&](const std::string& line, const std::string& part) {
    auto r = client->request_line(line);
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? "" : r.error().message));
    const json j = json::parse(r.value());
    CHECK(j["ok"] == false);
    CHECK_MESSAGE(contains(j["error"].get<std::string>(), part), j["error"].get<std::string>());
  };
  expect_error("this is not json", "malformed JSON");
  expect_error(R"({"cmd":"launch"})", "unknown command");
  expect_error(R"({"cmd":"set_speed","speed_mps":99})", "out of range [0, 10]");
  expect_error(std::string(10000, 'a'),
               "longer than 4096 bytes");  // one error, the rest of the line discarded
  auto ok = client->request(json{{"cmd", "pause"}});
  REQUIRE(ok.ok());
  CHECK(ok.value()["ok"] == true);
  ControlCommand c;
  REQUIRE(f.queue.try_pop(c));
  CHECK(c.kind == CommandKind::kPause);
  CHECK_FALSE(f.queue.try_pop(c));  // nothing from the bad lines
}

TEST_CASE("server: two requests in one write, several clients at once") {
  ServerFixture f;
  REQUIRE(f.server.start().ok());
  auto c1 = ControlClient::connect(f.path);
  auto c2 = ControlClient::connect(f.path);
  REQUIRE(c1.ok());
  REQUIRE(c2.ok());
  auto r1 = c1->request_line("{\"cmd\":\"pause\"}\n{\"cmd\":\"resume\"}");
  REQUIRE(r1.ok());
  CHECK(json::parse(r1.value())["cmd"] == "pause");
  auto r2 = c2->request(json{{"cmd", "clear_fault"}});
  REQUIRE(r2.ok());
  CHECK(r2.value()["ok"] == true);
  auto r1b =
      c1->request_line(R"({"cmd":"status"})");  // the second answer of the first write is already waiting
  REQUIRE(r1b.ok());
  CHECK(json::parse(r1b.value())["cmd"] == "resume");
  CHECK(f.server.last_seq() == 3);
  CHECK(f.server.connections_accepted() == 2);
}

TEST_CASE("server: peer credentials (SO_PEERCRED) are those of the connecting process") {
  ServerFixture f;
  REQUIRE(f.server.start().ok());
  auto client = ControlClient::connect(f.path);
  REQUIRE(client.ok());
  REQUIRE(client->request(json{{"cmd", "status"}}).ok());
  const PeerCredentials peer = f.server.last_peer();
  CHECK(peer.pid == getpid());
  CHECK(peer.uid == static_cast<std::int64_t>(getuid()));
  CHECK(peer.gid == static_cast<std::int64_t>(getgid()));
}

TEST_CASE("server: socket mode 0660, stale socket removed, live socket and non-socket paths refused") {
  ServerFixture f;
  // A stale socket file (bound, then its process gone).
  {
    const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strcpy(addr.sun_path, f.path.c_str());
    REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0);
    close(fd);  // file remains, nobody listens
  }
  REQUIRE(f.server.start().ok());
  struct stat st {};
  REQUIRE(lstat(f.path.c_str(), &st) == 0);
  CHECK(S_ISSOCK(st.st_mode));
  CHECK((st.st_mode & 0777) == 0660);

  CommandQueue other_queue;
  ControlServer second(options_for(f.path), other_queue, {}, {});
  auto refused = second.start();
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().code == ErrorCode::kInUse);

  const std::string plain = ipc::test::unique_socket_path("plain");
  {
    std::FILE* file = std::fopen(plain.c_str(), "w");
    std::fclose(file);
  }
  ControlServer third(options_for(plain), other_queue, {}, {});
  auto not_socket = third.start();
  REQUIRE_FALSE(not_socket.ok());
  CHECK(contains(not_socket.error().message, "not a socket"));
  unlink(plain.c_str());

  f.server.stop();
  CHECK(lstat(f.path.c_str(), &st) != 0);  // removed on stop
}

TEST_CASE("server: the socket is given to the configured group when that group exists") {
  group* g = getgrnam("users");
  if (g == nullptr) return;
  const std::string path = ipc::test::unique_socket_path("group");
  CommandQueue queue;
  ControlServerOptions o = options_for(path);
  o.group = "users";
  ControlServer server(o, queue, {}, {});
  REQUIRE(server.start().ok());
  struct stat st {};
  REQUIRE(lstat(path.c_str(), &st) == 0);
  if (getuid() == 0) CHECK(st.st_gid == g->gr_gid);
  server.stop();
}

TEST_CASE("client: clear errors when no daemon listens") {
  const std::string path = ipc::test::unique_socket_path("none");
  auto missing = ControlClient::connect(path);
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == ErrorCode::kMissing);
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strcpy(addr.sun_path, path.c_str());
  REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0);
  close(fd);
  auto refused = ControlClient::connect(path);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().code == ErrorCode::kConnectionRefused);
  CHECK(contains(refused.error().message, "not running"));
  unlink(path.c_str());
}

TEST_CASE("server: a full queue is reported, not blocked on") {
  ServerFixture f;
  for (std::size_t i = 0; i < kCommandQueueCapacity; ++i) REQUIRE(f.queue.try_push(ControlCommand{}));
  const std::string r = f.server.handle_line(R"({"cmd":"pause"})");
  CHECK(contains(r, "queue is full"));
  CHECK(f.server.last_seq() == 0);
}

TEST_CASE(
    "parse: an error quoting a long non-ASCII command is still valid JSON (fuzz_control_line finding)") {
  // 40 two-byte characters: the 64-byte excerpt of the unknown command must not cut one in half.
  std::string cmd = "c";
  for (int i = 0; i < 40; ++i) cmd += "\xd9\x8b";
  const auto r = parse_control_request(R"({"cmd":")" + cmd + R"("})", ControlLimits{});
  REQUIRE_FALSE(r.ok());
  const std::string reply = error_response(r.error().message);
  REQUIRE(nlohmann::json::accept(reply));
  const std::string said = nlohmann::json::parse(reply)["error"];
  CHECK(said.find("unknown command \"c\xd9\x8b") != std::string::npos);
  CHECK(said.find("\xef\xbf\xbd") == std::string::npos);  // no replacement character: nothing was cut in half
}
