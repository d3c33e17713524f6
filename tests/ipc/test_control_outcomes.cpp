// Replies that tell the truth (docs/design.md §14): the control server answers a command only with the loop's
// decision (applied at cycle N / no change / rejected, why), drops a command whose deadline passed before the
// loop could take it, and at its stop says "rejected: stopping" for what still waits. Real socket, real
// client; the test plays the loop (it pops commands and pushes outcomes).
#include <doctest/doctest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "bikesim/ipc/clock.hpp"
#include "bikesim/ipc/control_client.hpp"
#include "bikesim/ipc/control_server.hpp"
#include "control_test_support.hpp"
#include "ring_test_support.hpp"

using namespace bikesim;
using namespace bikesim::ipc;
using namespace bikesim::ipc::test;  // parse, error_of, contains (control_test_support.hpp)
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

struct LoopPlayingFixture {
  std::string path = ipc::test::unique_socket_path("outcome");
  CommandQueue commands;
  OutcomeQueue outcomes;
  ControlServer server;
  LoopPlayingFixture()
      : server(
            [this] {
              ControlServerOptions o;
              o.socket_path = path;
              return o;
            }(),
            commands, {}, {}, &outcomes) {
    spdlog::set_level(spdlog::level::warn);
    REQUIRE(server.start().ok());
  }
  ~LoopPlayingFixture() {
    server.stop();
    unlink(path.c_str());
  }
  // The command the "loop" takes next (waits until the server queued it).
  ControlCommand take() {
    ControlCommand c;
    for (int i = 0; i < 2000 && !commands.try_pop(c); ++i) std::this_thread::sleep_for(1ms);
    return c;
  }
};

}  // namespace

TEST_CASE("parse: id, deadline_ns, at_cycle and shape, and what is allowed for each") {
  auto p = parse(R"({"cmd":"perturb","kind":"roll","amplitude_Nm":3,"duration_s":0.1,"shape":"half-sine",)"
                 R"("at_cycle":12345,"deadline_ns":99,"id":"trial-7"})");
  REQUIRE(p.ok());
  CHECK(p->command.perturb_shape == core::PulseShape::kHalfSine);
  CHECK(p->command.has_at_cycle);
  CHECK(p->command.at_cycle == 12345);
  CHECK(p->command.deadline_ns == 99);
  CHECK(p->id == "trial-7");
  CHECK(parse(R"({"cmd":"pause","id":4})")->id == 4);
  CHECK_FALSE(parse(R"({"cmd":"pause"})")->command.has_at_cycle);
  CHECK(parse(R"({"cmd":"status","id":1})").ok());

  CHECK(
      contains(error_of(R"({"cmd":"pause","at_cycle":-1})"), "\"at_cycle\" = -1 must be an integer in [0, "));
  CHECK(contains(error_of(R"({"cmd":"pause","at_cycle":1.5})"), "must be an integer"));
  CHECK(contains(error_of(R"({"cmd":"pause","at_cycle":"7"})"), "must be an integer"));
  CHECK(contains(error_of(R"({"cmd":"pause","at_cycle":18446744073709551615})"), "9007199254740992]"));
  CHECK(contains(error_of(R"({"cmd":"pause","deadline_ns":0})"),
                 "\"deadline_ns\" = 0 must be an integer in [1, "));
  CHECK(contains(error_of(R"({"cmd":"pause","id":{"a":1}})"), "\"id\" must be an integer or a string"));
  CHECK(contains(error_of(R"({"cmd":"pause","id":")" + std::string(65, 'x') + "\"}"), "at most 64 bytes"));
  CHECK(contains(error_of(R"({"cmd":"status","at_cycle":5})"),
                 "unknown field \"at_cycle\" for status (allowed: id)"));
  CHECK(contains(
      error_of(R"({"cmd":"perturb","kind":"roll","amplitude_Nm":3,"duration_s":0.1,"shape":"square"})"),
      "\"shape\" must be \"rectangular\" or \"half-sine\""));
  CHECK(contains(error_of(R"({"cmd":"pause","frob":1})"), "(allowed: id, deadline_ns, at_cycle)"));
}

TEST_CASE("server: the reply is the loop's decision, with its cycle and the request's id") {
  LoopPlayingFixture f;
  auto client = ControlClient::connect(f.path);
  REQUIRE(client.ok());
  std::thread loop([&] {
    const ControlCommand pause = f.take();
    REQUIRE(pause.kind == CommandKind::kPause);
    CHECK(pause.deadline_ns > monotonic_ns());  // the server gave it the default deadline
    f.outcomes.try_push({pause.seq, 4242, OutcomeKind::kApplied, RejectReason::kNone});
    const ControlCommand resume = f.take();
    f.outcomes.try_push({resume.seq, 4243, OutcomeKind::kNoChange, RejectReason::kNone});
    const ControlCommand perturb = f.take();
    f.outcomes.try_push({perturb.seq, 4244, OutcomeKind::kRejected, RejectReason::kFaultLatched});
  });
  auto applied = client->request(json{{"cmd", "pause"}, {"id", 17}}, 5s);
  auto unchanged = client->request(json{{"cmd", "resume"}}, 5s);
  auto rejected = client->request(
      json{{"cmd", "perturb"}, {"kind", "roll"}, {"amplitude_Nm", 1}, {"duration_s", 0.1}}, 5s);
  loop.join();
  REQUIRE(applied.ok());
  CHECK(applied.value()["ok"] == true);
  CHECK(applied.value()["outcome"] == "applied");
  CHECK(applied.value()["cycle"] == 4242);
  CHECK(applied.value()["id"] == 17);
  REQUIRE(unchanged.ok());
  CHECK(unchanged.value()["outcome"] == "no change");
  REQUIRE(rejected.ok());
  CHECK(rejected.value()["ok"] == false);
  CHECK(rejected.value()["outcome"] == "rejected");
  CHECK(rejected.value()["reason_code"] == "fault_latched");
  CHECK(contains(rejected.value()["error"].get<std::string>(), "clear-fault first"));
}

TEST_CASE("server: no reply before the loop decides, a command past its deadline is never queued") {
  LoopPlayingFixture f;
  auto client = ControlClient::connect(f.path);
  REQUIRE(client.ok());
  // Nothing decided it: no reply at all, whatever the wait (a guess would be a lie).
  auto silent = client->request(json{{"cmd", "pause"}}, 300ms);
  CHECK_FALSE(silent.ok());
  const ControlCommand queued = f.take();
  CHECK(queued.kind == CommandKind::kPause);
  // Its late decision still reaches the client that asked.
  f.outcomes.try_push({queued.seq, 7, OutcomeKind::kRejected, RejectReason::kDeadlinePassed});
  auto late = client->request_line(R"({"cmd":"status"})", 5s);  // the pause's reply comes first
  REQUIRE(late.ok());
  CHECK(contains(late.value(), "\"reason_code\":\"deadline_passed\""));

  auto fresh = ControlClient::connect(f.path);  // (the status reply still waits on the first connection)
  REQUIRE(fresh.ok());
  auto expired =
      fresh->request(json{{"cmd", "resume"}, {"deadline_ns", 1}, {"at_cycle", 777}, {"id", "r1"}}, 5s);
  REQUIRE(expired.ok());
  CHECK(expired.value()["outcome"] == "rejected");
  CHECK(expired.value()["reason_code"] == "deadline_passed");
  CHECK_FALSE(expired.value().contains("cycle"));  // the loop never saw it
  CHECK_FALSE(expired.value().contains("seq"));    // nor numbered it
  CHECK(expired.value()["at_cycle"] == 777);       // which request it was: its at_cycle and id
  CHECK(expired.value()["id"] == "r1");
  ControlCommand none;
  CHECK_FALSE(f.commands.try_pop(none));
}

TEST_CASE("server: at stop, commands still waiting for the loop are answered 'rejected: stopping'") {
  auto f = std::make_unique<LoopPlayingFixture>();
  auto client = ControlClient::connect(f->path);
  REQUIRE(client.ok());
  std::thread stopper([&] {
    const ControlCommand c = f->take();
    CHECK(c.kind == CommandKind::kSetSpeed);
    f->server.stop();
  });
  auto reply = client->request(json{{"cmd", "set_speed"}, {"speed_mps", 3.0}, {"at_cycle", 4321}}, 5s);
  stopper.join();
  REQUIRE(reply.ok());
  CHECK(reply.value()["outcome"] == "rejected");
  CHECK(reply.value()["reason_code"] == "stopping");
  CHECK(reply.value()["seq"].get<std::uint64_t>() > 0);  // the server had numbered it
  CHECK(reply.value()["at_cycle"] == 4321);
  CHECK_FALSE(reply.value().contains("cycle"));
}

TEST_CASE("server: a client that leaves before its outcome does not disturb the others") {
  LoopPlayingFixture f;
  {
    auto gone = ControlClient::connect(f.path);
    REQUIRE(gone.ok());
    REQUIRE(gone->send_only(json{{"cmd", "pause"}}).ok());
    const ControlCommand c = f.take();
    std::this_thread::sleep_for(
        50ms);  // let the server see the hang-up before the outcome (either order is fine)
    f.outcomes.try_push({c.seq, 1, OutcomeKind::kApplied, RejectReason::kNone});
  }
  auto client = ControlClient::connect(f.path);
  REQUIRE(client.ok());
  std::thread loop([&] {
    const ControlCommand c = f.take();
    f.outcomes.try_push({c.seq, 2, OutcomeKind::kApplied, RejectReason::kNone});
  });
  auto reply = client->request(json{{"cmd", "resume"}, {"id", "mine"}}, 5s);
  loop.join();
  REQUIRE(reply.ok());
  CHECK(reply.value()["id"] == "mine");
  CHECK(reply.value()["cycle"] == 2);
}

namespace {
// The next reply on `client` within 5 s (fails the test when none comes).
json next_reply(ControlClient& client) {
  auto r = client.receive(5s);
  REQUIRE(r.ok());
  REQUIRE(r.value().has_value());
  return *r.value();
}
const json kSetSpeed{{"cmd", "set_speed"}, {"speed_mps", 3.0}};
}  // namespace

TEST_CASE("server: a pause is never turned away for the commands others left waiting") {
  LoopPlayingFixture f;
  auto flood = ControlClient::connect(f.path);
  REQUIRE(flood.ok());
  auto operator_client = ControlClient::connect(f.path);
  REQUIRE(operator_client.ok());

  SUBCASE("the loop's queue: its last slots are kept for pause and shutdown") {
    // The loop takes nothing: other commands fill the queue up to its reserved slots, and are then refused.
    for (std::size_t i = 0; i < kCommandQueueCapacity; ++i) REQUIRE(flood->send_only(kSetSpeed).ok());
    for (std::size_t i = 0; i < kReservedQueueSlots; ++i) {
      const json refused = next_reply(*flood);
      CHECK(refused["ok"] == false);
      CHECK(contains(refused.dump(), "command queue is full"));
    }
    REQUIRE(operator_client->send_only(json{{"cmd", "pause"}}).ok());
    ControlCommand c;
    std::size_t taken = 0;
    bool pause_queued = false;
    for (int i = 0; i < 5000 && !pause_queued; ++i) {
      if (!f.commands.try_pop(c)) {
        std::this_thread::sleep_for(1ms);
        continue;
      }
      ++taken;
      pause_queued = c.kind == CommandKind::kPause;
    }
    CHECK(pause_queued);
    CHECK(taken == kCommandQueueCapacity - kReservedQueueSlots + 1);
  }

  SUBCASE("the waiting replies: kMaxWaitingReplies scheduled commands of one client do not block a pause") {
    std::thread loop([&] {  // schedules every command it takes: each stays waiting for its cycle
      ControlCommand c;
      for (std::size_t taken = 0; taken < kMaxWaitingReplies;) {
        if (!f.commands.try_pop(c)) {
          std::this_thread::sleep_for(100us);
          continue;
        }
        ++taken;
        while (!f.outcomes.try_push({c.seq, 0, OutcomeKind::kScheduled, RejectReason::kNone}))
          std::this_thread::sleep_for(100us);
      }
    });
    for (std::size_t i = 0; i < kMaxWaitingReplies; ++i) {
      json scheduled = kSetSpeed;
      scheduled["at_cycle"] = 1'000'000'000 + i;
      REQUIRE(flood->send_only(scheduled).ok());
      CHECK(next_reply(*flood)["outcome"] == "scheduled");
    }
    loop.join();
    REQUIRE(flood->send_only(kSetSpeed).ok());
    CHECK(next_reply(*flood)["reason_code"] == "too_many_waiting");
    // The operator's pause is queued for the loop, not refused.
    REQUIRE(operator_client->send_only(json{{"cmd", "pause"}}).ok());
    CHECK(f.take().kind == CommandKind::kPause);
  }

  SUBCASE("a pause is bounded per connection instead") {
    for (std::size_t i = 0; i < kMaxWaitingPausesPerConnection + 1; ++i)
      REQUIRE(operator_client->send_only(json{{"cmd", "pause"}}).ok());
    CHECK(next_reply(*operator_client)["reason_code"] == "too_many_waiting");
    for (std::size_t i = 0; i < kMaxWaitingPausesPerConnection; ++i)
      CHECK(f.take().kind == CommandKind::kPause);
  }
}
