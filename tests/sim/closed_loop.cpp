#include "closed_loop.hpp"

#include <algorithm>
#include <cmath>

namespace bikesim::sim::test {

hal::Rig::VirtualView view_of(const core::Vector5& x, double speed_mps) {
  hal::Rig::VirtualView v;
  v.yaw_rad = x[core::kYaw];
  v.roll_rad = x[core::kRoll];
  v.steer_rad = x[core::kSteer];
  v.roll_rate_radps = x[core::kRollRate];
  v.steer_rate_radps = x[core::kSteerRate];
  v.speed_mps = speed_mps;
  return v;
}

ClosedLoopResult run_closed_loop(VirtualRig& rig, core::SimulatorStep& step,
                                 const ClosedLoopOptions& options) {
  ClosedLoopResult result;
  if (options.record) result.trace.reserve(options.cycles);
  for (std::size_t k = 0; k < options.cycles; ++k) {
    const hal::RigMeasurement m = rig.read();
    core::StepInput in;
    in.sensor_torque_Nm = m.steer_torque_Nm;
    in.steer_angle_rad = m.steer_angle_rad;
    in.speed_mps = options.use_measured_speed ? m.speed_mps : options.speed_mps;
    const core::StepOutput& out = step.step(in);
    rig.command(out.steer_rate_command_radps);
    rig.present(view_of(out.x, out.speed_mps));
    if (options.record) {
      result.trace.push_back({static_cast<double>(k) * static_cast<double>(options.period_ns) * 1e-9, out.x,
                              out.u[core::kSteerTorque], m.steer_torque_Nm, rig.last_rider_torque_Nm(),
                              rig.physics().truth().steering.upper_angle_rad, out.steer_rate_command_radps});
    }
    rig.end_cycle(options.period_ns);
    result.max_abs_roll_rad = std::max(result.max_abs_roll_rad, std::abs(out.x[core::kRoll]));
    result.cycles_run = k + 1;
    if (std::abs(out.x[core::kRoll]) > options.stop_when_roll_above_rad) break;
  }
  return result;
}

}  // namespace bikesim::sim::test
