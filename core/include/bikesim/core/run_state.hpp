#pragma once
// The daemon's state machine states (DESIGN section 5). Numeric values are part of the ring ABI and the CSV.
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

}  // namespace bikesim::core
