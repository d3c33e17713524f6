// The closed loop of Algorithm 1 (core::SimulatorStep) through CanRig + the emulator in-process, hands off at
// a fixed 5 m/s, against the same loop through VirtualRig (the same hal/sim plant without CAN). The CAN path
// adds scaling to integer drive units and 16-bit sensor counts but no delay (both read the values sampled
// after the previous cycle's command), so the two runs must agree closely.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "bikesim/can/can_rig.hpp"
#include "bikesim/core/bicycle_parameters.hpp"
#include "bikesim/core/simulator_step.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "bikesim/sim/virtual_rig.hpp"
#include "test_canopen_support.hpp"

using namespace bikesim;

namespace {
constexpr int kCycles = 3000;
constexpr double kRoll0 = 0.05;  // rad

std::vector<double> run(hal::Rig& rig, const std::function<void()>& after_cycle) {
  core::SimulatorConfig scfg;
  core::SimulatorStep step(core::BicycleParameters::benchmark(), scfg);
  core::Vector5 x0 = core::Vector5::Zero();
  x0[core::kRoll] = kRoll0;
  step.reset(x0, 5.0);
  std::vector<double> roll;
  for (int k = 0; k < kCycles; ++k) {
    const hal::RigMeasurement m = rig.read();
    core::StepInput in;
    in.sensor_torque_Nm = m.steer_torque_Nm;
    in.steer_angle_rad = m.steer_angle_rad;
    in.speed_mps = 5.0;
    const core::StepOutput& out = step.step(in);
    rig.command(out.steer_rate_command_radps);
    rig.end_cycle(1'000'000);
    after_cycle();
    roll.push_back(out.x[core::kRoll]);
  }
  return roll;
}
}  // namespace

TEST_CASE("closed loop through CAN matches the closed loop through VirtualRig") {
  sim::VirtualRigConfig plant;
  plant.torque_sensor.torque_noise_std_Nm = 0.0;

  sim::VirtualRig virt(plant);
  REQUIRE(virt.start());
  REQUIRE(virt.enable_now());
  const std::vector<double> roll_virtual = run(virt, [] {});

  can::LoopbackMedium medium(2);
  test::SimClock clock(&medium);
  rig::RigEmulatorConfig ecfg;
  ecfg.plant = plant;
  rig::RigEmulator emu(medium.endpoint(1), ecfg, nullptr, {});
  clock.pump = [&](std::uint64_t t) { emu.poll(t); };
  emu.power_on(clock.now_ns());
  can::CanRig canrig(medium.endpoint(0), clock, ecfg.can);
  REQUIRE_MESSAGE(canrig.start(), canrig.error().c_str());
  REQUIRE_MESSAGE(canrig.enable_blocking(), canrig.error().c_str());
  const std::vector<double> roll_can = run(canrig, [&] { clock.sleep_for_ns(1'000'000); });
  CHECK(canrig.status() == hal::RigStatus::kEnabled);
  CHECK(canrig.counters().stale_cycles == 0);

  double max_roll = 0.0, max_diff = 0.0;
  for (int k = 0; k < kCycles; ++k) {
    max_roll = std::max(max_roll, std::abs(roll_virtual[k]));
    max_diff = std::max(max_diff, std::abs(roll_virtual[k] - roll_can[k]));
  }
  MESSAGE("max |roll| ", max_roll, " rad, max |roll_can - roll_virtual| ", max_diff,
          " rad, final roll virtual ", roll_virtual.back(), " can ", roll_can.back());
  CHECK(max_roll >= kRoll0);
  CHECK(max_diff < 0.005 * max_roll);  // measured: 4.4e-5 rad of 0.075 rad (0.06 %)
}
