// The RT loop's command gate (docs/design.md §14) on the in-process virtual rig: a command past its deadline
// is rejected and never applied; one with at_cycle is applied before the sample of exactly that cycle, and
// rejected (never applied late) when its cycle has passed, is too far ahead or cannot be scheduled; none of
// it allocates.
#include <doctest/doctest.h>

#include <array>
#include <vector>

#include "allocation_counter.hpp"
#include "bikesim/loop/rt_loop.hpp"
#include "virtual_loop_fixture.hpp"

using namespace bikesim;

namespace {

constexpr std::uint64_t kCycles = 1500;
constexpr std::uint64_t kPerturbAfter = 100, kPerturbCycles = 20, kSpeedAfter = 50;

ipc::ControlCommand command(ipc::CommandKind kind, std::uint64_t seq) {
  ipc::ControlCommand c;
  c.kind = kind;
  c.seq = seq;
  return c;
}

ipc::ControlCommand scheduled(ipc::ControlCommand c, std::uint64_t at_cycle) {
  c.has_at_cycle = true;
  c.at_cycle = at_cycle;
  return c;
}

// Plays the control server from the loop's own thread (the cycle hook): once RUNNING, it queues one command
// of every kind of the gate; it records each cycle's sample into preallocated arrays.
struct Script {
  loop::Controller* controller = nullptr;
  ipc::CommandQueue* queue = nullptr;
  std::uint64_t running_at = 0;  // 0: not RUNNING yet
  std::array<double, kCycles> t_phi_Nm{}, speed_mps{};
  std::array<std::uint8_t, kCycles> state{};

  void queue_commands(std::uint64_t k) {
    ipc::ControlCommand perturb = command(ipc::CommandKind::kPerturb, 1);
    perturb.amplitude_Nm = 5.0;
    perturb.duration_s = static_cast<double>(kPerturbCycles) * 1e-3;
    ipc::ControlCommand speed = command(ipc::CommandKind::kSetSpeed, 2);
    speed.speed_mps = 4.0;
    ipc::ControlCommand late_pause = command(ipc::CommandKind::kPause, 3);
    late_pause.deadline_ns = 1;  // long past: dropped, the state stays RUNNING
    ipc::ControlCommand passed =
        scheduled(command(ipc::CommandKind::kPerturb, 4), k);  // k is computed already
    passed.amplitude_Nm = 9.0;
    passed.duration_s = 0.01;
    ipc::ControlCommand far = scheduled(speed, k + 1 + ipc::kMaxScheduleAheadCycles + 1);
    far.seq = 5;
    const ipc::ControlCommand clear = scheduled(command(ipc::CommandKind::kClearFault, 6), k + 10);
    // Queued out of cycle order: the schedule sorts them.
    for (ipc::ControlCommand c : {scheduled(perturb, k + kPerturbAfter), scheduled(speed, k + kSpeedAfter),
                                  late_pause, passed, far, clear}) {
      queue->try_push(c);
    }
  }

  static void hook(void* context, std::uint64_t k) {
    auto& s = *static_cast<Script*>(context);
    const core::CycleRecord& r = s.controller->record();
    s.t_phi_Nm[k] = r.T_phi_Nm;
    s.speed_mps[k] = r.v_mps;
    s.state[k] = static_cast<std::uint8_t>(r.state);
    if (s.running_at == 0 && r.state == static_cast<std::uint64_t>(core::RunState::kRunning) && k > 0) {
      s.running_at = k;
      s.queue_commands(k);
    }
  }
};

}  // namespace

TEST_CASE(
    "the loop's gate: deadlines drop, at_cycle applies at exactly its cycle, late or far ones are rejected") {
  test::VirtualLoopFixture f;
  ipc::CommandQueue queue;
  ipc::OutcomeQueue outcomes;
  Script script;
  script.controller = &f.controller;
  script.queue = &queue;
  loop::LoopOptions options;
  options.max_cycles = kCycles;
  options.max_consecutive_overruns = 1000000;  // a shared machine: do not fault on its noise
  loop::RtLoop loop(f.controller, options, nullptr, &queue, &outcomes);
  loop.set_cycle_hook(&Script::hook, &script);
  {
    test::AllocationCounter counter;
    loop.run();
    CHECK(counter.allocations() == 0);
  }
  const std::uint64_t k = script.running_at;
  REQUIRE(k > 0);
  REQUIRE(k + kPerturbAfter + kPerturbCycles < kCycles);

  std::vector<ipc::CommandOutcome> by_seq(7);
  for (ipc::CommandOutcome o; outcomes.try_pop(o);) {
    REQUIRE(o.seq < by_seq.size());
    by_seq[o.seq] = o;
  }
  // The pulse: exactly kPerturbCycles samples from its cycle on, none before or after.
  CHECK(by_seq[1].kind == ipc::OutcomeKind::kApplied);
  CHECK(by_seq[1].cycle == k + kPerturbAfter);
  CHECK(script.t_phi_Nm[k + kPerturbAfter - 1] == 0.0);
  for (std::uint64_t i = 0; i < kPerturbCycles; ++i) CHECK(script.t_phi_Nm[k + kPerturbAfter + i] == 5.0);
  CHECK(script.t_phi_Nm[k + kPerturbAfter + kPerturbCycles] == 0.0);
  // The speed: the new value from its cycle's sample on.
  CHECK(by_seq[2].kind == ipc::OutcomeKind::kApplied);
  CHECK(by_seq[2].cycle == k + kSpeedAfter);
  CHECK(script.speed_mps[k + kSpeedAfter - 1] != 4.0);
  CHECK(script.speed_mps[k + kSpeedAfter] == 4.0);
  // Late, passed, too far, not schedulable: rejected with their reasons, and none of them acted.
  CHECK(by_seq[3].kind == ipc::OutcomeKind::kRejected);
  CHECK(by_seq[3].reason == ipc::RejectReason::kDeadlinePassed);
  CHECK(by_seq[4].reason == ipc::RejectReason::kCyclePassed);
  CHECK(by_seq[5].reason == ipc::RejectReason::kTooFarAhead);
  CHECK(by_seq[6].reason == ipc::RejectReason::kNotSchedulable);
  for (std::uint64_t i = k + 1; i < kCycles; ++i) {
    CHECK(script.state[i] == static_cast<std::uint8_t>(core::RunState::kRunning));
    CHECK(script.t_phi_Nm[i] != 9.0);
  }
}

TEST_CASE("the schedule keeps arrival order within a cycle and refuses the 257th waiting command") {
  loop::CommandSchedule schedule;
  for (std::uint64_t i = 0; i < ipc::kScheduleCapacity; ++i) {
    ipc::ControlCommand c = scheduled(command(ipc::CommandKind::kPerturb, i + 1), 1000 - (i % 3));
    REQUIRE(schedule.insert(c));
  }
  CHECK(schedule.full());
  CHECK_FALSE(schedule.insert(scheduled(command(ipc::CommandKind::kPause, 999), 5)));
  ipc::ControlCommand out;
  CHECK_FALSE(schedule.pop_due(997, out));
  std::uint64_t last_cycle = 0, last_seq = 0, popped = 0;
  while (schedule.pop_due(1000, out)) {
    CHECK(out.at_cycle >= last_cycle);
    if (out.at_cycle == last_cycle) CHECK(out.seq > last_seq);
    last_cycle = out.at_cycle;
    last_seq = out.seq;
    ++popped;
  }
  CHECK(popped == ipc::kScheduleCapacity);
}
