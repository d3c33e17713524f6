// The RT contract (docs/design.md §11) of the loop's cycle (Controller) on CanRig, in-process (LoopbackBus +
// the rig emulator, virtual time): boot enable through the per-cycle CiA 402 machine, a loop-declared fault,
// clear-fault, a drive fault (EMCY) and its clear with the fault reset, and a drive that stops answering,
// with a clear-fault that then fails. In every cycle: no heap allocation and no lifecycle (blocking) call of
// the rig.
#include <doctest/doctest.h>

#include <memory>

#include "allocation_counter.hpp"
#include "bikesim/can/can_rig.hpp"
#include "bikesim/config/config.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "contract_rig.hpp"
#include "in_process_rig.hpp"

using namespace bikesim;
using core::RunState;

namespace {
constexpr std::uint64_t kPeriod = 1'000'000;

struct Bench {
  test::InProcessRig bus;
  can::CanRig* can_rig = nullptr;
  rig::RigEmulator* emu = nullptr;
  std::unique_ptr<test::ContractRig> rig;
  config::Config cfg;
  std::unique_ptr<loop::Controller> controller;
  std::uint64_t k = 0, allocations = 0, seq = 0;
  int states_seen = 0;

  // torque: haptic_law = kinematic-torque, the drive in CST (mode 10) and the commands torques
  // (command_torque).
  explicit Bench(bool torque)
      : cfg(config::parse_config(
            torque ? "[run]\nspeed_mps = 9.0\n[simulator]\nhaptic_law = \"kinematic-torque\"\n"
                   : "[run]\nspeed_mps = 5.0\n",
            "test.toml")) {
    bus.ecfg.can.torque_mode = cfg.can_rig.torque_mode;  // what the loader derives from the haptic law
    bus.ecfg.plant.torque_sensor.torque_noise_std_Nm = 0.0;
    bus.power_on({{3000, rig::FaultAction::kEmcy, 0, 0x5000, 0x01}});
    can_rig = bus.rig.get();
    emu = bus.emu.get();
    rig = std::make_unique<test::ContractRig>(*can_rig);
    REQUIRE_MESSAGE(rig->start(), rig->error());  // lifecycle: boot, before the loop
    controller = std::make_unique<loop::Controller>(loop::controller_config(cfg), *rig);
    rig->arm(true);
  }
  // One loop cycle with the RT thread's calls counted; the emulator (which may allocate) runs outside.
  ipc::CommandOutcome cycle(ipc::CommandKind kind = ipc::CommandKind::kNone) {
    ipc::CommandOutcome o;
    {
      test::AllocationCounter counter;
      if (k == 0) controller->begin();
      if (kind != ipc::CommandKind::kNone) {
        ipc::ControlCommand c;
        c.kind = kind;
        c.seq = ++seq;
        o = controller->apply(c);
      }
      loop::CycleTiming t;
      t.cycle = k++;
      controller->cycle(t);
      if (ipc::CommandOutcome r; controller->take_resolved(r)) o = r;
      allocations += counter.allocations();
    }
    states_seen |= 1 << static_cast<int>(controller->state());
    bus.clock.sleep_for_ns(kPeriod);
    return o;
  }
  bool run_until(RunState s, int limit) {
    for (int i = 0; i < limit && controller->state() != s; ++i) cycle();
    return controller->state() == s;
  }
  // A clear-fault and the cycles until its outcome is final.
  ipc::CommandOutcome clear_fault(int limit) {
    ipc::CommandOutcome o = cycle(ipc::CommandKind::kClearFault);
    for (int i = 0; i < limit && o.kind == ipc::OutcomeKind::kPending; ++i) {
      const ipc::CommandOutcome r = cycle();
      if (r.kind != ipc::OutcomeKind::kPending) o = r;
    }
    return o;
  }
};
}  // namespace

namespace {
void check_contract(bool torque) {
  Bench b(torque);
  CHECK(b.can_rig->torque_mode() == torque);
  CHECK(b.can_rig->drive_mode() ==
        (torque ? can::Cia402Mode::kCyclicSyncTorque : can::Cia402Mode::kCyclicSyncVelocity));
  // Boot: CONFIGURING while the per-cycle machine enables the drive, then RUNNING (autostart).
  CHECK(b.controller->state() == RunState::kConfiguring);
  REQUIRE(b.run_until(RunState::kRunning, 100));
  CHECK(b.k > 3);  // shutdown, switch on, enable operation: one controlword per cycle
  CHECK(b.emu->drive_state() == can::Cia402State::kOperationEnabled);
  b.cycle();

  // A loop-declared fault, then clear-fault.
  b.controller->enter_fault(core::FaultCode::kOverruns);
  REQUIRE(b.run_until(RunState::kFault, 2));
  for (int i = 0; i < 300; ++i) b.cycle();  // quick stop, disable voltage
  CHECK_FALSE(b.emu->motor_powered());
  CHECK(b.clear_fault(100).kind == ipc::OutcomeKind::kApplied);
  REQUIRE(b.run_until(RunState::kRunning, 5000));

  // The emulator's EMCY at t = 3 s: FAULT (drive fault); clear-fault resets the drive's fault and enables it.
  REQUIRE(b.run_until(RunState::kFault, 5000));
  CHECK(b.rig->fault().kind == hal::RigFaultKind::kEmcy);
  for (int i = 0; i < 300; ++i) b.cycle();
  CHECK(b.emu->drive_state() == can::Cia402State::kFault);
  CHECK(b.clear_fault(600).kind == ipc::OutcomeKind::kApplied);
  CHECK(b.emu->drive_state() == can::Cia402State::kOperationEnabled);
  REQUIRE(b.run_until(RunState::kRunning, 5000));

  // The drive stops answering: FAULT (stale); a clear-fault then fails on the silent drive, and says so.
  b.emu->drive().set_tpdo_dropped(true);
  REQUIRE(b.run_until(RunState::kFault, 100));
  for (int i = 0; i < 300; ++i) b.cycle();
  const ipc::CommandOutcome refused = b.clear_fault(1000);
  CHECK(refused.kind == ipc::OutcomeKind::kRejected);
  CHECK(refused.reason == ipc::RejectReason::kEnableFailed);
  CHECK(b.controller->state() == RunState::kFault);
  CHECK(b.rig->status() == hal::RigStatus::kFault);
  for (int i = 0; i < 300; ++i) b.cycle();

  b.rig->arm(false);
  CHECK(b.allocations == 0);
  CHECK(b.rig->violations() == 0);
  CHECK(b.rig->cycle_calls() > 0);
  CHECK((b.states_seen & (1 << static_cast<int>(RunState::kFault))) != 0);
  CHECK(b.can_rig->target_velocity_units() == 0);
  // The text of the last fault, made here off the "RT thread".
  CHECK(b.rig->describe(b.rig->fault()).find("no fresh PDO") != std::string::npos);
}
}  // namespace

TEST_CASE(
    "RT contract on CanRig in-process: no allocation, no lifecycle call, over faults, clears, a silent "
    "drive") {
  check_contract(false);
}

TEST_CASE(
    "RT contract on CanRig in-process in torque mode (CST, kinematic-torque): no allocation, no lifecycle "
    "call, "
    "over faults, clears, a silent drive") {
  check_contract(true);
}
