#pragma once
// Test helper: Algorithm 1 (core::SimulatorStep) closed through a VirtualRig in virtual time, as the daemon's
// loop will do it. Per cycle: m = rig.read(); out = step.step({T_S, delta_pi, speed});
// rig.command(out.steer_rate_command); rig.present(view of out.x); rig.end_cycle(period).
#include <cstddef>
#include <vector>

#include "bikesim/core/simulator_step.hpp"
#include "bikesim/sim/virtual_rig.hpp"

namespace bikesim::sim::test {

struct ClosedLoopSample {
  double t_s;
  core::Vector5 x;
  double T_delta_Nm;        // virtual torque computed by the step
  double sensor_torque_Nm;  // T_S read
  double rider_torque_Nm;   // what the simulated rider applied during the previous period
  double handlebar_rad;     // true upper-assembly angle
  double command_radps;
};

struct ClosedLoopOptions {
  double speed_mps = 5.0;  // fixed speed passed to the step (the paper's runs)
  bool use_measured_speed = false;
  std::size_t cycles = 3000;
  std::uint64_t period_ns = 1'000'000;
  bool record = true;                     // fill the trace (allocates before the loop: reserve)
  double stop_when_roll_above_rad = 1e9;  // stop early (a fall)
};

struct ClosedLoopResult {
  std::vector<ClosedLoopSample> trace;
  double max_abs_roll_rad = 0.0;
  std::size_t cycles_run = 0;
};

// The rig must be started and enabled; the step reset to x0 (and the handlebar put at x0's steer by the
// caller).
ClosedLoopResult run_closed_loop(VirtualRig& rig, core::SimulatorStep& step,
                                 const ClosedLoopOptions& options);

hal::Rig::VirtualView view_of(const core::Vector5& x, double speed_mps);

}  // namespace bikesim::sim::test
