// CanRig in a torque mode (haptic_law = kinematic-torque) against the rig emulator over an in-process bus, in
// virtual time: CST (mode 10) chosen from 0x6502, profile torque (4) as the fallback, a drive with neither
// refused at start, RPDO1 mapping the target torque 0x6071, torque commands scaled to per mille of the rated
// torque and applied by the emulated drive, velocity commands ignored.
#include <doctest/doctest.h>

#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "bikesim/can/can_rig.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "in_process_rig.hpp"

using namespace bikesim;
using namespace bikesim::can;

namespace {
constexpr std::uint64_t kPeriod = 1'000'000;

struct TorqueBench : test::InProcessRig {
  explicit TorqueBench(bool cst = true, bool tq = true) {
    ecfg.supports_cst = cst;
    ecfg.supports_tq = tq;
    ecfg.can.torque_mode = true;  // what the loader sets for haptic_law = kinematic-torque
    ecfg.plant.torque_sensor.torque_noise_std_Nm = 0.0;
    power_on();
  }
  hal::RigMeasurement cycle(double torque_Nm) {
    return run_cycle(kPeriod, [&] { rig->command_torque(torque_Nm); });
  }
};
}  // namespace

TEST_CASE(
    "torque mode: CST (10) from 0x6502, RPDO1 maps 0x6071, a torque command reaches the emulated motor") {
  TorqueBench b;
  REQUIRE_MESSAGE(b.rig->start(), b.rig->error());
  REQUIRE_MESSAGE(b.rig->enable_blocking(), b.rig->error());
  CHECK(b.rig->torque_mode());
  CHECK(b.rig->drive_mode() == Cia402Mode::kCyclicSyncTorque);
  auto& od = b.emu->drive().od();
  CHECK(od.get_u32(0x6060, 0) == 10);
  CHECK(od.get_u32(0x1600, 2) == 0x60710010);  // target torque, int16
  CHECK(b.rig->torque_units_from_Nm(10.78) == 1000);
  CHECK(b.rig->torque_units_from_Nm(-1.078) == -100);
  CHECK(b.rig->torque_units_from_Nm(50.0) == 1000);  // never beyond the rated torque
  hal::RigMeasurement m{};
  for (int k = 0; k < 200; ++k) m = b.cycle(0.5);
  CHECK(m.health == hal::kHealthOk);
  CHECK(m.motor_torque_Nm == doctest::Approx(0.5).epsilon(0.03));  // 46 per mille = 0.496 N m
  CHECK(m.steer_rate_radps > 0.5);                                 // the free shaft accelerates
  // A velocity command has no effect in torque mode; a zero torque leaves the motor unpowered in torque.
  b.rig->command(5.0);
  for (int k = 0; k < 20; ++k) m = b.cycle(0.0);
  CHECK(m.motor_torque_Nm == doctest::Approx(0.0));
  // The RT path stays allocation-free in torque mode.
  bikesim::test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) b.cycle(0.2);
  CHECK(counter.allocations() == 0);
  CHECK(b.rig->disable_blocking());
}

TEST_CASE(
    "torque mode: a drive without CST runs profile torque (4), one without either is refused at start") {
  TorqueBench tq(false, true);
  REQUIRE_MESSAGE(tq.rig->start(), tq.rig->error());
  CHECK(tq.rig->drive_mode() == Cia402Mode::kProfileTorque);
  CHECK(tq.emu->drive().od().get_u32(0x6060, 0) == 4);

  TorqueBench none(false, false);
  CHECK_FALSE(none.rig->start());
  const std::string error = none.rig->error();
  CHECK(error.find("CST nor profile torque") != std::string::npos);
  CHECK(error.find("kinematic-torque") != std::string::npos);
}
