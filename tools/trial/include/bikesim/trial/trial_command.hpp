#pragma once
// The control command of one protocol action: the same for the offline run (`bikesim simulate --protocol`,
// which hands it to the Controller) and the daemon run (`bikesimctl trial run`, which sends it as
// ipc::command_to_json).
#include "bikesim/core/trial_protocol.hpp"
#include "bikesim/ipc/control_protocol.hpp"

namespace bikesim::trial {

// x0 in radians, the pulse duration in seconds (duration_cycles x dt_s); seq, at_cycle and deadline left
// unset.
[[nodiscard]] ipc::ControlCommand command_for(const core::TrialAction& action, double dt_s);

}  // namespace bikesim::trial
