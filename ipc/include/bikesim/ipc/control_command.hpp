#pragma once
// A validated control command as the RT loop receives it (fixed size, no strings, no allocation), and the
// queue that carries it from the control-socket thread to the loop (docs/design.md §8).
#include <cstdint>
#include <string_view>

#include "bikesim/core/pulse_shape.hpp"
#include "bikesim/ipc/spsc_queue.hpp"

namespace bikesim::ipc {

enum class CommandKind : std::uint32_t {
  kNone = 0,
  kSetSpeed = 1,  // speed_mps
  kReset = 2,     // has_x0 ? x0 : the configured initial state
  kPause = 3,
  kResume = 4,
  kPerturb = 5,  // perturb_axis, perturb_shape, amplitude_Nm, duration_s
  kClearFault = 6,
  kShutdown = 7,
  kCancel = 8,  // cancel_seq: take a scheduled (at_cycle) command out of the loop's schedule before its cycle
};

enum class PerturbAxis : std::uint32_t {
  kRoll = 0,   // T_phi pulse (a push on the virtual bicycle's roll)
  kSteer = 1,  // T_delta pulse (added to the steer torque)
};

struct ControlCommand {
  std::uint64_t seq = 0;  // assigned by the server, strictly increasing from 1; the loop echoes the highest
                          // applied seq in CycleRecord::command_ack
  CommandKind kind = CommandKind::kNone;
  PerturbAxis perturb_axis = PerturbAxis::kRoll;
  core::PulseShape perturb_shape = core::PulseShape::kRectangular;
  double speed_mps = 0.0;
  double amplitude_Nm = 0.0;
  double duration_s = 0.0;
  bool has_x0 = false;
  // x0 = [phi_rad, delta_rad, phidot_radps, deltadot_radps] (converted from the request's degrees).
  double x0[4] = {0.0, 0.0, 0.0, 0.0};
  // The loop drops (rejects, never applies) a command it takes off the queue after this CLOCK_MONOTONIC time
  // (docs/design.md §14). 0: no deadline (in-process callers, tests).
  std::uint64_t deadline_ns = 0;
  // Scheduled: applied before the sample of loop cycle `at_cycle` (not earlier, never later; rejected if that
  // cycle has passed when the loop takes it).
  bool has_at_cycle = false;
  std::uint64_t at_cycle = 0;
  std::uint64_t cancel_seq = 0;  // kCancel
};

inline constexpr std::size_t kCommandQueueCapacity = 64;
using CommandQueue = SpscQueue<ControlCommand, kCommandQueueCapacity>;

[[nodiscard]] constexpr std::string_view to_string(CommandKind k) {
  switch (k) {
    case CommandKind::kNone: return "none";
    case CommandKind::kSetSpeed: return "set_speed";
    case CommandKind::kReset: return "reset";
    case CommandKind::kPause: return "pause";
    case CommandKind::kResume: return "resume";
    case CommandKind::kPerturb: return "perturb";
    case CommandKind::kClearFault: return "clear_fault";
    case CommandKind::kShutdown: return "shutdown";
    case CommandKind::kCancel: return "cancel";
  }
  return "unknown";
}

}  // namespace bikesim::ipc
