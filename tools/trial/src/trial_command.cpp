#include "bikesim/trial/trial_command.hpp"

#include "bikesim/core/units.hpp"

namespace bikesim::trial {

ipc::ControlCommand command_for(const core::TrialAction& a, double dt_s) {
  ipc::ControlCommand c;
  switch (a.kind) {
    case core::TrialActionKind::kSetSpeed:
      c.kind = ipc::CommandKind::kSetSpeed;
      c.speed_mps = a.speed_mps;
      break;
    case core::TrialActionKind::kReset:
      c.kind = ipc::CommandKind::kReset;
      c.has_x0 = a.has_x0;
      for (std::size_t i = 0; i < 4; ++i) c.x0[i] = a.x0_deg[i] * core::kRadPerDeg;
      break;
    case core::TrialActionKind::kPerturb:
      c.kind = ipc::CommandKind::kPerturb;
      c.perturb_axis = a.axis == core::PulseAxis::kRoll ? ipc::PerturbAxis::kRoll : ipc::PerturbAxis::kSteer;
      c.perturb_shape = a.shape;
      c.amplitude_Nm = a.amplitude_Nm;
      c.duration_s = static_cast<double>(a.duration_cycles) * dt_s;
      break;
  }
  return c;
}

}  // namespace bikesim::trial
