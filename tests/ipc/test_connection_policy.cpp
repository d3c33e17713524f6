// The control server's connection policy (limits per user and in all, probation slots, idle deadlines) and
// the rate-limited log, as plain bookkeeping: no sockets, explicit time points.
#include <doctest/doctest.h>

#include <vector>

#include "connection_policy.hpp"
#include "log_throttle.hpp"

using namespace bikesim::ipc;
using namespace bikesim::ipc::detail;
using namespace std::chrono_literals;

namespace {
ConnectionLimits small_limits() {
  ConnectionLimits l;
  l.max_clients = 4;
  l.max_per_uid = 2;
  l.probation_slots = 2;
  l.idle_timeout = 5s;
  return l;
}
}  // namespace

TEST_CASE("policy: regular slots are limited per uid and in all, then connections go on probation") {
  ConnectionPolicy p(small_limits());
  const auto t0 = Clock::time_point{} + 100s;
  CHECK(p.admit(1000, t0).slot.kind == SlotKind::kRegular);
  CHECK(p.admit(1000, t0).slot.kind == SlotKind::kRegular);
  const Admission third = p.admit(1000, t0);  // uid 1000 has its 2
  CHECK(third.slot.kind == SlotKind::kProbation);
  CHECK_FALSE(third.evict_id.has_value());
  // Another user still gets regular slots until all 4 are taken.
  CHECK(p.admit(2000, t0).slot.kind == SlotKind::kRegular);
  const Slot last_regular = p.admit(2000, t0).slot;
  CHECK(last_regular.kind == SlotKind::kRegular);
  CHECK(p.admit(3000, t0).slot.kind == SlotKind::kProbation);  // all 4 taken
  CHECK(p.regular() == 4);
  CHECK(p.probation() == 2);
  CHECK(p.regular_per_uid().at(1000) == 2);
  // A freed regular slot is regular again for its user.
  p.release(last_regular);
  CHECK(p.regular() == 3);
  CHECK(p.admit(2000, t0).slot.kind == SlotKind::kRegular);
}

TEST_CASE("policy: a full probation pool evicts the oldest connection of the user holding the most") {
  ConnectionLimits l = small_limits();
  l.max_clients = 0;  // everything goes on probation
  ConnectionPolicy p(l);
  const auto t0 = Clock::time_point{} + 100s;
  const Slot a1 = p.admit(1, t0).slot;
  const Slot b1 = p.admit(2, t0).slot;
  // Full: uid 1 and uid 2 hold one each; the oldest (a1) goes.
  const Admission a2 = p.admit(1, t0);
  REQUIRE(a2.evict_id.has_value());
  CHECK(*a2.evict_id == a1.id);
  // Now uid 1 holds a2, uid 2 holds b1; a third uid 1 connection evicts uid 1's... both hold one: the oldest
  // is b1.
  const Admission a3 = p.admit(1, t0);
  REQUIRE(a3.evict_id.has_value());
  CHECK(*a3.evict_id == b1.id);
  // uid 1 now holds both; an operator with uid 2 evicts uid 1's oldest (a2), not nothing.
  const Admission b2 = p.admit(2, t0);
  REQUIRE(b2.evict_id.has_value());
  CHECK(*b2.evict_id == a2.slot.id);
  CHECK(p.probation() == 2);
}

TEST_CASE("policy: no probation slots refuses the newcomer itself") {
  ConnectionLimits l = small_limits();
  l.max_clients = 0;
  l.probation_slots = 0;
  ConnectionPolicy p(l);
  const Admission a = p.admit(1, Clock::time_point{});
  REQUIRE(a.evict_id.has_value());
  CHECK(*a.evict_id == a.slot.id);
}

TEST_CASE("policy: idle deadlines, a request extends a regular one, not a probation one") {
  ConnectionPolicy p(small_limits());
  const auto t0 = Clock::time_point{} + 100s;
  Slot regular = p.admit(1, t0).slot;
  CHECK(p.admit(1, t0).slot.kind == SlotKind::kRegular);
  Slot probation = p.admit(1, t0).slot;
  REQUIRE(probation.kind == SlotKind::kProbation);
  CHECK_FALSE(ConnectionPolicy::is_idle(regular, t0 + 4s));
  CHECK(ConnectionPolicy::is_idle(regular, t0 + 5s));
  p.on_request(regular, t0 + 4s);
  p.on_request(probation, t0 + 4s);
  CHECK_FALSE(ConnectionPolicy::is_idle(regular, t0 + 8s));
  CHECK(ConnectionPolicy::is_idle(regular, t0 + 9s));
  CHECK(ConnectionPolicy::is_idle(probation, t0 + 5s));
}

TEST_CASE("policy: probation allows shutdown, pause and status only") {
  CHECK(ConnectionPolicy::allowed_on_probation(true, CommandKind::kNone));
  CHECK(ConnectionPolicy::allowed_on_probation(false, CommandKind::kShutdown));
  CHECK(ConnectionPolicy::allowed_on_probation(false, CommandKind::kPause));
  for (CommandKind k : {CommandKind::kResume, CommandKind::kSetSpeed, CommandKind::kReset,
                        CommandKind::kPerturb, CommandKind::kClearFault})
    CHECK_FALSE(ConnectionPolicy::allowed_on_probation(false, k));
}

TEST_CASE("policy: releasing twice does not free someone else's slot") {
  ConnectionPolicy p(small_limits());
  const Slot s = p.admit(1, Clock::time_point{}).slot;
  CHECK(p.admit(2, Clock::time_point{}).slot.kind == SlotKind::kRegular);
  p.release(s);
  p.release(s);
  CHECK(p.regular() == 1);
  CHECK(p.regular_per_uid().count(2) == 1);
}

TEST_CASE("log throttle: a burst per window, the rest counted and reported once per window") {
  LogThrottle t(3, 10s);
  const auto t0 = Clock::time_point{} + 1000s;
  int logged = 0;
  for (int i = 0; i < 100; ++i) logged += t.admit(t0 + std::chrono::milliseconds(i)) ? 1 : 0;
  CHECK(logged == 3);
  CHECK(t.suppressed_total() == 97);
  REQUIRE(t.report_due().has_value());
  CHECK(*t.report_due() == t0 + 10s);
  CHECK(t.take_suppressed(t0 + 9s, false) == 0);  // the window has not ended
  CHECK(t.take_suppressed(t0 + 10s, false) == 97);
  CHECK(t.take_suppressed(t0 + 10s, false) == 0);  // reported once
  CHECK_FALSE(t.report_due().has_value());
  // The next window logs its own burst again.
  CHECK(t.admit(t0 + 11s));
}

TEST_CASE("log throttle: force reports the current window's count (at shutdown)") {
  LogThrottle t(1, 10s);
  const auto t0 = Clock::time_point{} + 1000s;
  CHECK(t.admit(t0));
  CHECK_FALSE(t.admit(t0));
  CHECK_FALSE(t.admit(t0));
  CHECK(t.take_suppressed(t0 + 1s, true) == 2);
  CHECK(t.take_suppressed(t0 + 1s, true) == 0);
}
