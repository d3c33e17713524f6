#pragma once
// The daemon's state machine states (docs/design.md §5). Numeric values are part of the ring ABI and the CSV.
#include <cstdint>
#include <string_view>

namespace bikesim::core {

enum class RunState : std::uint8_t {
  kInit = 0,
  kConfiguring = 1,
  kReady = 2,
  kRunning = 3,
  kPaused = 4,
  kFallen = 5,
  kFault = 6,
  kStopped = 7,
};

[[nodiscard]] constexpr std::string_view to_string(RunState s) {
  switch (s) {
    case RunState::kInit: return "INIT";
    case RunState::kConfiguring: return "CONFIGURING";
    case RunState::kReady: return "READY";
    case RunState::kRunning: return "RUNNING";
    case RunState::kPaused: return "PAUSED";
    case RunState::kFallen: return "FALLEN";
    case RunState::kFault: return "FAULT";
    case RunState::kStopped: return "STOPPED";
  }
  return "UNKNOWN";
}

// Why the loop entered FAULT (CycleRecord::fault_code; docs/design.md §5). Part of the ring ABI.
enum class FaultCode : std::uint8_t {
  kNone = 0,
  kStaleRigData = 1,    // no fresh sensor/drive data for safety.stale_cycles_max cycles
  kDriveFault = 2,      // the drive reports a fault (statusword / EMCY)
  kNonFiniteState = 3,  // the state estimate became NaN/inf
  kSteerEndStop = 4,    // |delta_pi| beyond safety.steer_angle_max_deg
  kOverruns = 5,        // loop.max_consecutive_overruns consecutive overrun cycles
  kRigFault = 6,        // the rig backend reports a fault (bus off, node lost, ...)
  kEnableFailed = 7,    // clear_fault could not re-enable the drive
};

[[nodiscard]] constexpr std::string_view to_string(FaultCode f) {
  switch (f) {
    case FaultCode::kNone: return "none";
    case FaultCode::kStaleRigData: return "stale rig data";
    case FaultCode::kDriveFault: return "drive fault";
    case FaultCode::kNonFiniteState: return "non-finite state";
    case FaultCode::kSteerEndStop: return "steer beyond end-stop";
    case FaultCode::kOverruns: return "consecutive overruns";
    case FaultCode::kRigFault: return "rig fault";
    case FaultCode::kEnableFailed: return "enable failed";
  }
  return "unknown";
}

}  // namespace bikesim::core
