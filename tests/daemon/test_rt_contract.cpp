// The RT contract (docs/design.md §11) of the loop on the virtual rig: in every state (RUNNING, FAULT from a
// drive fault and from stale data, a clear-fault the drive refuses, a clear-fault that works and the move
// back to x0, PAUSED, FALLEN), the RT thread makes no heap allocation and no lifecycle (blocking) call of the
// rig; each command gets the outcome of the state table.
#include <doctest/doctest.h>

#include <string>
#include <thread>
#include <vector>

#include "allocation_counter.hpp"
#include "bikesim/config/config.hpp"
#include "bikesim/daemon/rig_factory.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/loop/rt_loop.hpp"
#include "bikesim/sim/virtual_rig.hpp"
#include "contract_rig.hpp"

using namespace bikesim;

namespace {

// What the loop thread does at given cycles (from the cycle hook, on the RT thread, allocation-free).
struct Script {
  sim::VirtualRig* rig = nullptr;
  ipc::CommandQueue* commands = nullptr;
  std::uint64_t seq = 0;
  void push(ipc::CommandKind kind) {
    ipc::ControlCommand c;
    c.kind = kind;
    c.seq = ++seq;
    (void)commands->try_push(c);
  }
  void inject_drive_fault(bool on) {
    sim::FaultInjection f;
    f.drive_fault = on;
    rig->inject(f);
  }
  void at(std::uint64_t k) {
    switch (k) {
      case 200: inject_drive_fault(true); break;             // FAULT (drive fault)
      case 300: push(ipc::CommandKind::kClearFault); break;  // refused: the drive still faults
      case 400: inject_drive_fault(false); break;
      case 401: push(ipc::CommandKind::kClearFault); break;  // applied, then the move back to x0
      case 402: push(ipc::CommandKind::kClearFault); break;  // no change (READY, or rejected busy)
      case 1800: push(ipc::CommandKind::kPause); break;
      case 1900: push(ipc::CommandKind::kResume); break;
      case 2000: {
        sim::FaultInjection f;
        f.steer_encoder_stale = true;  // FAULT (stale rig data)
        rig->inject(f);
        break;
      }
      case 2100:
        rig->inject({});
        push(ipc::CommandKind::kClearFault);
        break;
      case 2101: push(ipc::CommandKind::kReset); break;
      case 5000: push(ipc::CommandKind::kShutdown); break;
      default: break;
    }
  }
};

struct Outcomes {
  std::vector<ipc::CommandOutcome> all;
  [[nodiscard]] int count(ipc::OutcomeKind kind, ipc::RejectReason reason = ipc::RejectReason::kNone) const {
    int n = 0;
    for (const auto& o : all) n += (o.kind == kind && o.reason == reason) ? 1 : 0;
    return n;
  }
};

}  // namespace

namespace {

// The loop over the script above on the virtual rig configured by `toml`, on its own (RT) thread.
void check_contract(const std::string& toml) {
  const config::Config cfg = config::parse_config(toml, "test.toml");
  const auto virtual_rig = daemon::make_virtual_rig(cfg);
  test::ContractRig rig(*virtual_rig);
  REQUIRE(rig.start());  // lifecycle, on this (the supervisor's) thread
  loop::Controller controller(loop::controller_config(cfg), rig);
  controller.begin();

  ipc::CommandQueue commands;
  ipc::OutcomeQueue outcomes;
  loop::LoopOptions options;
  options.period_ns = 200'000;  // virtual time advances 1 ms per cycle whatever the wall-clock period
  options.max_cycles = 6000;
  options.max_consecutive_overruns = 1'000'000;  // a loaded test machine must not add an overrun fault
  loop::RtLoop loop(controller, options, nullptr, &commands, &outcomes);
  Script script{virtual_rig.get(), &commands};
  loop.set_cycle_hook([](void* s, std::uint64_t k) { static_cast<Script*>(s)->at(k); }, &script);

  rig.arm(true);
  std::uint64_t allocations = 1;
  std::thread rt([&] {
    test::AllocationCounter counter;  // counts this (the RT) thread only
    loop.run();
    allocations = counter.allocations();
  });
  rt.join();
  rig.arm(false);

  CHECK(allocations == 0);
  CHECK(rig.violations() == 0);
  CHECK(rig.cycle_calls() > 3 * 4000);
  CHECK(controller.shutdown_requested());
  CHECK(loop.progress().outcomes_dropped.load() == 0);

  Outcomes got;
  for (ipc::CommandOutcome o; outcomes.try_pop(o);) got.all.push_back(o);
  CHECK(got.all.size() == 8);
  CHECK(got.count(ipc::OutcomeKind::kPending) == 0);  // pending outcomes are published once resolved
  CHECK(got.count(ipc::OutcomeKind::kRejected, ipc::RejectReason::kEnableFailed) == 1);
  CHECK(got.count(ipc::OutcomeKind::kApplied) == 6);  // 2 clear-faults, pause, resume, reset, shutdown
  CHECK(got.count(ipc::OutcomeKind::kNoChange) +
            got.count(ipc::OutcomeKind::kRejected, ipc::RejectReason::kBusy) ==
        1);
  for (const auto& o : got.all) CHECK(o.cycle > 0);
}

}  // namespace

TEST_CASE(
    "RT contract on the virtual rig: no allocation and no lifecycle call from the RT thread, over faults and "
    "clear-faults") {
  check_contract("[run]\nspeed_mps = 5.0\n");
}

TEST_CASE(
    "RT contract on the virtual rig in torque mode (kinematic-torque): no allocation and no lifecycle call, "
    "over "
    "faults, clear-faults and the homing in torque") {
  // 9 m/s: above about 7 m/s the static steer stiffness of the law is positive, hands-off bars stay bounded.
  check_contract("[run]\nspeed_mps = 9.0\n[simulator]\nhaptic_law = \"kinematic-torque\"\n");
}

TEST_CASE("the contract checker itself: a lifecycle call from the cycle thread is counted") {
  const config::Config cfg = config::parse_config("", "test.toml");
  sim::VirtualRig virtual_rig(cfg.virtual_rig);
  test::ContractRig rig(virtual_rig);
  REQUIRE(rig.start());
  rig.arm(true);
  (void)rig.read();
  CHECK(rig.violations() == 0);
  rig.stop();
  (void)rig.describe({});
  CHECK(rig.violations() == 2);
  std::thread other([&] { rig.stop(); });  // another thread (the supervisor) may
  other.join();
  CHECK(rig.violations() == 2);
}
