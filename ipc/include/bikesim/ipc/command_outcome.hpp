#pragma once
// What became of one control command (docs/design.md §15): applied (at cycle N), rejected (with a reason), or
// no change (the state already was what the command asks for). The RT loop decides it from the state table
// (command_table.hpp) and hands it back to the control thread; the reply, its wording and the exit code come
// from it. Fixed size, no strings: the loop produces it without allocating.
#include <cstdint>
#include <string_view>

#include "bikesim/ipc/spsc_queue.hpp"

namespace bikesim::ipc {

enum class OutcomeKind : std::uint8_t {
  kPending = 0,   // accepted by the loop, decided in a later cycle (clear_fault while the drive enables)
  kApplied = 1,   // the loop changed its state or parameters at `cycle`
  kRejected = 2,  // not applied, never will be; `reason` says why
  kNoChange = 3,  // allowed, but the state already is what the command asks for
};

enum class RejectReason : std::uint8_t {
  kNone = 0,
  kFaultLatched = 1,    // FAULT: only clear_fault, set_speed and shutdown act; `clear-fault` first
  kFallen = 2,          // FALLEN: the bicycle fell; `reset` first
  kNotRunning = 3,      // perturb acts only while RUNNING
  kNotStarted = 4,      // the loop has not reached READY yet (drive still enabling at boot)
  kEnableFailed = 5,    // clear_fault: the drive did not reach "operation enabled" (the rig's fault says why)
  kBusy = 6,            // clear_fault: the previous one is still enabling the drive
  kDeadlinePassed = 7,  // the command reached the loop after its deadline: dropped, never applied
  kUnknownCommand = 8,  // CommandKind the loop does not know
  kStillFaulty = 9,     // clear_fault: the measurements that caused the fault are still not finite
  kHoming = 10,         // resume: the handlebars are still moving to x0 after reset / clear-fault
  kDriveDisabled =
      11,  // run.enable_drive = false: resume cannot start a run; clear_fault cannot reset the drive
};

struct CommandOutcome {
  std::uint64_t seq = 0;    // ControlCommand::seq it answers
  std::uint64_t cycle = 0;  // loop cycle at which it was decided (applied: from this cycle's sample on)
  OutcomeKind kind = OutcomeKind::kPending;
  RejectReason reason = RejectReason::kNone;  // kRejected only
};

// From the loop to the control thread (the loop never waits: a full queue drops, counted by the loop).
inline constexpr std::size_t kOutcomeQueueCapacity = 64;
using OutcomeQueue = SpscQueue<CommandOutcome, kOutcomeQueueCapacity>;

[[nodiscard]] constexpr std::string_view to_string(OutcomeKind k) {
  switch (k) {
    case OutcomeKind::kPending:
      return "pending";
    case OutcomeKind::kApplied:
      return "applied";
    case OutcomeKind::kRejected:
      return "rejected";
    case OutcomeKind::kNoChange:
      return "no change";
  }
  return "unknown";
}

// The operator-facing reason (what is wrong and what to do).
[[nodiscard]] constexpr std::string_view to_string(RejectReason r) {
  switch (r) {
    case RejectReason::kNone:
      return "none";
    case RejectReason::kFaultLatched:
      return "a fault is latched; run clear-fault first";
    case RejectReason::kFallen:
      return "the bicycle has fallen; run reset first";
    case RejectReason::kNotRunning:
      return "only while RUNNING";
    case RejectReason::kNotStarted:
      return "the loop is not ready yet (the drive is still enabling)";
    case RejectReason::kEnableFailed:
      return "the drive did not enable; see the rig fault in the log";
    case RejectReason::kBusy:
      return "a clear-fault is already enabling the drive";
    case RejectReason::kDeadlinePassed:
      return "reached the loop after its deadline; dropped";
    case RejectReason::kUnknownCommand:
      return "unknown command";
    case RejectReason::kStillFaulty:
      return "the cause of the fault persists (the rig's measurements are not finite)";
    case RejectReason::kHoming:
      return "the handlebars are still moving to x0 after reset / clear-fault; retry when they are there";
    case RejectReason::kDriveDisabled:
      return "run.enable_drive = false: the drive stays disabled (no run, no fault reset of the drive)";
  }
  return "unknown";
}

}  // namespace bikesim::ipc
