// VirtualRig::read/command/end_cycle/present (and the closed loop through core::SimulatorStep) do not
// allocate: the shared counting hook of tests/support (operator new and the malloc family, per thread).
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>

#include "allocation_counter.hpp"
#include "bikesim/core/simulator_step.hpp"
#include "bikesim/sim/virtual_rig.hpp"
#include "closed_loop.hpp"

using namespace bikesim;
using namespace bikesim::sim;

TEST_CASE("the hook counts (self-check)") {
  bikesim::test::AllocationCounter counter;
  auto p = std::make_unique<int>(3);
  CHECK(counter.allocations() == 1);
}

TEST_CASE(
    "no allocation in VirtualRig's per-cycle calls, for every rider kind and with faults, in both drive "
    "modes") {
  for (auto kind :
       {RiderConfig::Kind::kHandsOff, RiderConfig::Kind::kBalance, RiderConfig::Kind::kTorqueScript})
    for (bool torque_mode : {false, true}) {
      CAPTURE(static_cast<int>(kind));
      CAPTURE(torque_mode);
      VirtualRigConfig cfg;
      cfg.rider.kind = kind;
      cfg.drive.torque_mode = torque_mode;  // haptic_law = kinematic-torque: command_torque() drives it
      std::unique_ptr<Rider> rider;
      if (kind == RiderConfig::Kind::kTorqueScript) {
        cfg.rider.torque_script_path = std::string(BIKESIM_REFERENCE_DIR) + "/fig3a-rig-log.csv";
        auto script = load_torque_script(cfg.rider.torque_script_path);
        REQUIRE(script.script.has_value());
        rider = std::make_unique<TorqueScriptRider>(std::move(*script.script));
      } else {
        std::string error;
        rider = make_rider(cfg.rider, error);
      }
      VirtualRig rig(cfg, std::move(rider));
      REQUIRE(rig.start());
      REQUIRE(rig.enable_now());
      CHECK(rig.torque_mode() == torque_mode);
      core::SimulatorConfig scfg;
      if (torque_mode) scfg.haptic_law = core::HapticLaw::kKinematicTorque;
      core::SimulatorStep step(core::BicycleParameters::benchmark(), scfg);
      core::Vector5 x0;
      x0 << 0, 0.1, 0.05, 0, 0;
      step.reset(x0, 3.0);
      bikesim::test::AllocationCounter counter;
      for (int k = 0; k < 2000; ++k) {
        const auto m = rig.read();
        const auto& out = step.step({m.steer_torque_Nm, m.steer_angle_rad, 3.0, 0.0, 0.0});
        rig.command(out.steer_rate_command_radps);        // ignored in torque mode
        rig.command_torque(out.motor_torque_command_Nm);  // ignored in a velocity mode
        rig.present(sim::test::view_of(out.x, out.speed_mps));
        rig.end_cycle(1'000'000);
        if (k == 1000) rig.request_disable(true);  // the fault path (quick stop) is RT too
        if (k == 1200) rig.request_enable();       // clear-fault
        if (k == 1500) rig.request_disable(false);
        if (k == 1700) rig.request_enable();
        (void)rig.status();
        (void)rig.fault();
      }
      CHECK(counter.allocations() == 0);
    }
}
