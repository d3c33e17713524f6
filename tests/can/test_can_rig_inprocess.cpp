// CanRig (master) against the rig emulator (drive + sensor node + hal/sim plant) over an in-process bus, in
// virtual time: boot, enable, commands, scaling, every fault injection, a dead master, and the RT path's
// allocation-freedom.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/sdo_abort.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "in_process_rig.hpp"

using bikesim::core::kPi;

using namespace bikesim;
using namespace bikesim::can;

namespace {
constexpr std::uint64_t kPeriod = 1'000'000;

struct Bench : test::InProcessRig {
  explicit Bench(const std::vector<rig::FaultEvent>& faults = {}, bool pv_only = false) : InProcessRig(true) {
    ecfg.supports_csv = !pv_only;
    ecfg.plant.torque_sensor.torque_noise_std_Nm = 0.0;
    power_on(faults);
  }
  // One loop cycle as the daemon runs it.
  hal::RigMeasurement cycle(double rate_radps) {
    return run_cycle(kPeriod, [&] { rig->command(rate_radps); });
  }
  void boot_and_enable() {
    REQUIRE_MESSAGE(rig->start(), rig->error());
    REQUIRE_MESSAGE(rig->enable_blocking(), rig->error());
  }
  // Runs until the rig reports a fault (max `limit` cycles); returns the cycles it took, -1 if none.
  int cycles_to_fault(double rate, int limit) {
    for (int k = 0; k < limit; ++k) {
      cycle(rate);
      if (rig->status() == hal::RigStatus::kFault) return k + 1;
    }
    return -1;
  }
  // After a fault: cycles until the master commands disable voltage with zero target and the (emulated)
  // drive's power stage is off. The master's own view of the statusword may be stale then (TPDOs dropped), so
  // the truth is taken from the emulator.
  int cycles_to_disabled(int limit) {
    for (int k = 0; k < limit; ++k) {
      const Cia402State s = emu->drive_state();
      if (rig->controlword() == cw::kDisableVoltage && rig->target_velocity_units() == 0 &&
          s != Cia402State::kOperationEnabled && s != Cia402State::kQuickStopActive &&
          s != Cia402State::kFaultReactionActive && !emu->motor_powered()) {
        return k;
      }
      cycle(1.0);
    }
    return -1;
  }
};
}  // namespace

TEST_CASE("boot configures the drive by SDO, starts both nodes and enables through the 402 state machine") {
  Bench b;
  b.boot_and_enable();
  CHECK(b.rig->status() == hal::RigStatus::kEnabled);
  CHECK(b.rig->drive_mode() == Cia402Mode::kCyclicSyncVelocity);
  CHECK(b.emu->drive_state() == Cia402State::kOperationEnabled);
  CHECK(b.emu->drive().nmt_state() == NmtState::kOperational);
  CHECK(b.emu->sensor().nmt_state() == NmtState::kOperational);
  // What the master wrote into the drive's dictionary (docs/design.md §6).
  auto& od = b.emu->drive().od();
  struct Expected {
    std::uint16_t index;
    std::uint8_t sub;
    std::uint32_t value;
  };
  const Expected written[] = {
      {0x6060, 0, 9},          {0x1016, 1, ((127u << 16) | 200u)},
      {0x1017, 0, 50},         {0x1400, 1, 0x201},
      {0x1400, 2, 1},          {0x1600, 0, 2},
      {0x1600, 1, 0x60400010}, {0x1600, 2, 0x60FF0020},
      {0x1800, 1, 0x181},      {0x1A00, 1, 0x60410010},
      {0x1A00, 2, 0x60640020}, {0x1801, 1, 0x281},
      {0x1A01, 1, 0x606C0020}, {0x1A01, 2, 0x60770010},
  };
  for (const Expected& e : written) {
    INFO("object 0x" << std::hex << e.index << " sub " << int(e.sub));
    CHECK(od.get_u32(e.index, e.sub) == e.value);
  }
  CHECK(b.emu->sensor().od().get_u32(0x1A00, 1) == 0x64010110);
  CHECK(b.emu->sensor().od().get_u32(0x1A00, 2) == 0x20100020);
  for (int k = 0; k < 100; ++k) {
    const hal::RigMeasurement m = b.cycle(0.0);
    CHECK(m.health == hal::kHealthOk);
  }
  // The drive's consumer watches our heartbeat (armed by the first one after 0x1016 was written).
  CHECK(b.logged("heartbeat consumer armed"));
  CHECK(b.rig->counters().bad_dlc_frames == 0);
  CHECK(b.rig->counters().unexpected_frames == 0);
  CHECK(b.emu->unexpected_frames() == 0);
  CHECK(b.rig->disable_blocking());
  CHECK(b.emu->drive_state() == Cia402State::kSwitchOnDisabled);
  CHECK_FALSE(b.emu->motor_powered());
  CHECK(b.emu->drive().nmt_state() == NmtState::kOperational);  // NMT stays
}

TEST_CASE("before start() nothing is fresh, and the receive ids cover what the rig listens to") {
  Bench b;
  const hal::RigMeasurement m = b.rig->read();
  CHECK((m.health & hal::kSteerAngleStale) != 0);
  CHECK((m.health & hal::kDriveNotEnabled) != 0);
  b.rig->end_cycle(kPeriod);  // sends nothing before start()
  CHECK(b.medium.endpoint(0).sent() == 0);
  const auto ids = b.rig->receive_ids();
  const std::uint32_t expected[] = {0x581, 0x582, 0x701, 0x702, 0x081, 0x082, 0x181, 0x281, 0x182};
  for (std::uint32_t id : expected) CHECK(std::find(ids.begin(), ids.end(), id) != ids.end());
}

TEST_CASE("a drive without CSV in 0x6502 is run in profile velocity") {
  Bench b({}, true);
  b.boot_and_enable();
  CHECK(b.rig->drive_mode() == Cia402Mode::kProfileVelocity);
  CHECK(b.emu->drive().od().get_u32(0x6060, 0) == 3);
}

TEST_CASE("velocity commands are scaled to counts/s and the measured motion comes back in SI units") {
  Bench b;
  CHECK(b.rig->velocity_units_from_radps(2 * kPi) == 152000);
  CHECK(b.rig->velocity_units_from_radps(-1.0) == -24192);  // -152000 / 2pi = -24191.55
  CHECK(b.rig->radps_from_velocity_units(152000) == doctest::Approx(2 * kPi));
  CHECK(b.rig->torque_Nm_from_units(1000) == doctest::Approx(10.78));
  CHECK(b.rig->steer_torque_Nm_from_counts(2048) == doctest::Approx(43.0));
  CHECK(b.rig->velocity_units_from_radps(1e12) == 2147483647);
  b.boot_and_enable();
  hal::RigMeasurement m{};
  for (int k = 0; k < 300; ++k) m = b.cycle(1.0);
  CHECK(m.health == hal::kHealthOk);
  CHECK(m.steer_rate_radps == doctest::Approx(1.0).epsilon(0.05));
  CHECK(m.steer_angle_rad > 0.2);
  CHECK(m.steer_angle_rad < 0.35);
  CHECK(b.rig->target_velocity_units() == b.rig->velocity_units_from_radps(1.0));
  // The rollers turn at 5 m/s: the rear-wheel count gives the speed.
  CHECK(m.speed_mps == doctest::Approx(5.0).epsilon(0.02));
  CHECK(m.rear_wheel_angle_rad > 0.0);
  // The backend clamps beyond max_steer_rate_radps.
  b.cycle(100.0);
  CHECK(b.rig->target_velocity_units() ==
        b.rig->velocity_units_from_radps(b.rig->config().max_steer_rate_radps));
  b.cycle(std::numeric_limits<double>::quiet_NaN());
  CHECK(b.rig->target_velocity_units() == 0);
}

TEST_CASE("bus load of one cycle comes from the frames in use") {
  Bench b;
  const BusLoad l = b.rig->bus_load(0.001);
  // RPDO1 6 B, SYNC 0 B, drive TPDO1 6 B, TPDO2 6 B, sensor TPDO1 6 B, plus 3 heartbeats (1 B) every 50 ms.
  const double bits = 4 * can_frame_bits_worst_case(6) + can_frame_bits_worst_case(0) + 3 * 65 / 50.0;
  CHECK(l.bits_per_cycle == doctest::Approx(bits));
  CHECK(l.frames_per_cycle == doctest::Approx(5 + 3 / 50.0));
  CHECK(l.load_fraction == doctest::Approx(bits / 1000.0));
}

TEST_CASE("a missing cycle is flagged stale, N of them are a fault") {
  Bench b({{100.0, rig::FaultAction::kDropTpdo, 3.0, 0, 0}});
  b.boot_and_enable();
  bool saw_stale = false;
  for (int k = 0; k < 140; ++k) {
    const hal::RigMeasurement m = b.cycle(0.5);
    saw_stale |= (m.health & hal::kSteerAngleStale) != 0;
  }
  CHECK(saw_stale);
  CHECK(b.rig->status() == hal::RigStatus::kEnabled);  // 3 cycles < stale_cycles_to_fault = 10
  CHECK(b.rig->counters().stale_cycles >= 3);
}

TEST_CASE("every injected fault ends in FAULT with zero command and the drive disabled") {
  struct Case {
    const char* name;
    rig::FaultEvent event;
    const char* error_part;
  };
  const Case cases[] = {
      {"drop-tpdo", {200, rig::FaultAction::kDropTpdo, 500, 0, 0}, "no fresh PDO"},
      {"wrong-dlc", {200, rig::FaultAction::kWrongDlc, 500, 0, 0}, "no fresh PDO"},
      {"stop-sensor", {200, rig::FaultAction::kStopSensor, 0, 0, 0}, "sensor TPDO1"},
      {"emcy",
       {200, rig::FaultAction::kEmcy, 0, 0x2310, 0x03},
       "EMCY from drive node 1: 0x2310 Continuous over-current"},
      {"stall-heartbeat",
       {200, rig::FaultAction::kStallHeartbeat, 1000, 0, 0},
       "heartbeat of drive node 1 lost"},
      {"reboot", {200, rig::FaultAction::kReboot, 0, 0, 0}, "rebooted"},
  };
  for (const Case& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    Bench b({c.event});
    b.boot_and_enable();
    const int to_fault = b.cycles_to_fault(1.0, 1000);
    REQUIRE(to_fault > 0);
    const std::string text = b.rig->describe(b.rig->fault());
    CHECK(text.find(c.error_part) != std::string::npos);
    MESSAGE(std::string(c.name), ": fault after ", to_fault, " cycles: ", text);
    // The command is zero from the fault on.
    b.rig->command(2.0);
    CHECK(b.rig->target_velocity_units() == 0);
    // Bound: disable voltage at the latest disable_timeout_ms (200 ms) after the fault; the drive's own quick
    // stop is faster. 1 cycle = 1 ms.
    const int to_disabled = b.cycles_to_disabled(600);
    MESSAGE(std::string(c.name), ": drive disabled ", to_disabled, " cycles after the fault");
    CHECK(to_disabled >= 0);
    CHECK(to_disabled <= 205);
    CHECK(b.rig->status() == hal::RigStatus::kFault);
    CHECK(b.rig->read().health != hal::kHealthOk);
  }
}

TEST_CASE("an SDO abort during boot fails start() with the index and the abort named") {
  Bench b({{0, rig::FaultAction::kSdoAbort, 0, kSdoAbortInvalidValue, 0x6060}});
  CHECK_FALSE(b.rig->start());
  const std::string e = b.rig->error();
  CHECK(e.find("0x6060") != std::string::npos);
  CHECK(e.find("0x06090030") != std::string::npos);
  CHECK(e.find("Invalid value for parameter") != std::string::npos);
  CHECK(b.rig->status() != hal::RigStatus::kEnabled);
  CHECK_FALSE(b.rig->enable_blocking());
  CHECK(b.rig->fault().kind == hal::RigFaultKind::kNotStarted);
  CHECK_FALSE(b.emu->motor_powered());
}

// The one range CanRig keeps checking itself (can_rig_boot.cpp): a scale factor of 0 would saturate the
// drive's command or open its clamp. A config from the loader never has one (the schema's ranges); a struct
// built in code can.
TEST_CASE("a scale factor that is not > 0 fails start() naming it") {
  struct Case {
    const char* key;
    double can::CanRigConfig::*field;
  };
  for (const Case c : {Case{"rated_torque_Nm", &can::CanRigConfig::rated_torque_Nm},
                       Case{"max_steer_rate_radps", &can::CanRigConfig::max_steer_rate_radps}}) {
    CAPTURE(c.key);
    test::InProcessRig b(true);
    b.ecfg.can.*c.field = 0.0;
    b.power_on();
    CHECK_FALSE(b.rig->start());
    CHECK(
        std::string(b.rig->error()).find("can." + std::string(c.key) + " = 0: allowed a finite value > 0") !=
        std::string::npos);
  }
}

TEST_CASE("a missing node fails start() naming it") {
  Bench b;
  b.emu->sensor().set_silent(true);
  CHECK_FALSE(b.rig->start());
  CHECK(std::string(b.rig->error()).find("no boot-up message from sensor node 2") != std::string::npos);
}

TEST_CASE("the enable machine from a drive fault resets it first (0 -> 0x80 edge)") {
  Bench b({{100, rig::FaultAction::kEmcy, 0, 0x5000, 0x01}});
  b.boot_and_enable();
  REQUIRE(b.cycles_to_fault(0.0, 500) > 0);
  b.cycles_to_disabled(600);
  REQUIRE(b.emu->drive_state() == Cia402State::kFault);
  CHECK_MESSAGE(b.rig->enable_blocking(), b.rig->error());
  CHECK(b.emu->drive_state() == Cia402State::kOperationEnabled);
  CHECK(b.rig->status() == hal::RigStatus::kEnabled);
}

TEST_CASE(
    "a drive that never answers: the enable machine faults on the stale PDOs, within stale_cycles_to_fault") {
  Bench b;
  REQUIRE(b.rig->start());
  b.emu->drive().set_tpdo_dropped(true);
  int cycles = 0;
  b.rig->request_enable();
  while (b.rig->status() == hal::RigStatus::kEnabling && cycles < 1000) {
    b.cycle(1.0);
    ++cycles;
  }
  CHECK(b.rig->status() == hal::RigStatus::kFault);
  CHECK(cycles <= static_cast<int>(b.ecfg.can.stale_cycles_to_fault) + 1);
  CHECK(b.rig->describe(b.rig->fault()).find("no fresh PDO") != std::string::npos);
  CHECK(b.rig->target_velocity_units() == 0);
}

TEST_CASE("a 402 transition that does not happen times out (counted in cycles) naming the statusword") {
  Bench b;
  b.rig = std::make_unique<CanRig>(b.medium.endpoint(0), b.clock, [&] {
    CanRigConfig c = b.ecfg.can;
    c.stale_cycles_to_fault = 10000;  // let the transition's own timeout speak
    return c;
  }());
  REQUIRE(b.rig->start());
  // The drive's answers stop: the master never sees it leave Switch on disabled.
  b.emu->drive().set_tpdo_dropped(true);
  const std::uint64_t t0 = b.clock.now_ns();
  CHECK_FALSE(b.rig->enable_blocking());
  const std::string e = b.rig->error();
  CAPTURE(e);
  CHECK(e.find("still in Switch on disabled after 500 ms of controlword 0x0006") != std::string::npos);
  CHECK(e.find("statusword 0x0240 = Switch on disabled") != std::string::npos);
  CHECK(b.clock.now_ns() - t0 >= 500'000'000);
  CHECK(b.rig->status() == hal::RigStatus::kFault);
  CHECK(b.rig->fault().kind == hal::RigFaultKind::kEnableTimeout);
  b.emu->drive().set_tpdo_dropped(false);
  for (int k = 0; k < 20; ++k) b.cycle(1.0);
  CHECK(b.rig->controlword() == cw::kDisableVoltage);
  CHECK(b.rig->target_velocity_units() == 0);
  CHECK(b.emu->drive_state() == Cia402State::kSwitchOnDisabled);
}

TEST_CASE("a dead master: the drive's heartbeat consumer stops the motor on its own") {
  Bench b;
  b.boot_and_enable();
  for (int k = 0; k < 300; ++k) b.cycle(2.0);
  REQUIRE(b.emu->motor_powered());
  REQUIRE(b.emu->motor_rate_radps() > 1.5);
  // The master stops: no SYNC, no RPDO, no heartbeat. Time goes on for the emulator only.
  const std::uint64_t t_dead = b.clock.now_ns();
  std::uint64_t t_stopped = 0;
  for (int i = 0; i < 10000 && !t_stopped; ++i) {
    b.clock.sleep_for_ns(100'000);
    if (!b.emu->motor_powered()) t_stopped = b.clock.now_ns();
  }
  REQUIRE(t_stopped > 0);
  const double ms = double(t_stopped - t_dead) / 1e6;
  MESSAGE("motor unpowered ", ms, " ms after the master's last frame (0x1016 timeout 200 ms)");
  CHECK(ms >
        200.0 - 50.0);  // the consumer waits for its timeout (our last heartbeat may be up to 50 ms older)
  CHECK(ms < 200.0 + 600.0);  // timeout + quick stop from 2 rad/s
  CHECK(b.logged("heartbeat of node 127 lost"));
  CHECK(b.logged("EMCY 0x8130"));
  CHECK(b.emu->drive_state() == Cia402State::kFault);
  CHECK(std::abs(b.emu->motor_rate_radps()) < 0.05);
}

TEST_CASE("read, command and end_cycle do not allocate") {
  Bench b;
  b.boot_and_enable();
  for (int k = 0; k < 20; ++k) b.cycle(0.5);
  std::uint64_t allocations = 0;
  for (int k = 0; k < 200; ++k) {
    {
      bikesim::test::AllocationCounter counter;
      b.rig->read();
      b.rig->command(0.5);
      b.rig->end_cycle(kPeriod);
      allocations += counter.allocations();
    }
    b.clock.sleep_for_ns(kPeriod);  // the emulator (which may allocate) runs outside the counted scope
  }
  CHECK(allocations == 0);
}

// The cycle calls in every state: enabled, loop-declared fault, clear (the enable machine with its fault
// reset), a drive fault (EMCY), disabling, and a drive that never answers while enabling. The emulator (which
// may allocate) runs outside the counted scopes.
TEST_CASE(
    "no allocation in any state: fault, clear-fault, drive fault, disable, a drive that never answers") {
  Bench b({{400, rig::FaultAction::kEmcy, 0, 0x5000, 0x01}});
  b.boot_and_enable();
  std::uint64_t allocations = 0;
  int seen_states = 0;
  auto counted_cycle = [&](int k) {
    {
      bikesim::test::AllocationCounter counter;
      if (k == 100) b.rig->request_disable(true);  // the loop declares a fault
      if (k == 200) b.rig->request_enable();       // clear-fault
      if (k == 600) b.rig->request_enable();       // clear the EMCY's drive fault (fault reset first)
      if (k == 800) b.rig->request_disable(false);
      if (k == 900) {
        b.emu->drive().set_tpdo_dropped(true);  // the drive stops answering
        b.rig->request_enable();
      }
      b.rig->read();
      b.rig->command(0.5);
      b.rig->end_cycle(kPeriod);
      (void)b.rig->status();
      (void)b.rig->fault();
      allocations += counter.allocations();
    }
    seen_states |= 1 << static_cast<int>(b.rig->status());
    b.clock.sleep_for_ns(kPeriod);
  };
  for (int k = 0; k < 1200; ++k) counted_cycle(k);
  CHECK(allocations == 0);
  // Every RigStatus was visited.
  CHECK(seen_states == 0b11111);
  CHECK(b.rig->status() == hal::RigStatus::kFault);
  CHECK(b.rig->fault().kind == hal::RigFaultKind::kStalePdo);
}
