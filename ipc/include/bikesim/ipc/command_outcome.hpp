#pragma once
// What became of one control command (docs/design.md §15): applied (at cycle N), rejected (with a reason), or
// no change (the state already was what the command asks for). The RT loop decides it from the state table
// (command_table.hpp) and hands it back to the control thread; the reply, its wording and the exit code come
// from it. Fixed size, no strings: the loop produces it without allocating.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bikesim/ipc/spsc_queue.hpp"

namespace bikesim::ipc {

enum class OutcomeKind : std::uint8_t {
  kPending = 0,    // accepted by the loop, decided in a later cycle (clear_fault while the drive enables)
  kApplied = 1,    // the loop changed its state or parameters at `cycle`
  kRejected = 2,   // not applied, never will be; `reason` says why
  kNoChange = 3,   // allowed, but the state already is what the command asks for
  kScheduled = 4,  // at_cycle: in the loop's schedule for `cycle`; its final outcome follows at that cycle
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
  kCyclePassed = 12,     // at_cycle was already computed when the loop took the command: never applied late
  kScheduleFull = 13,    // kScheduleCapacity scheduled commands are waiting already
  kTooFarAhead = 14,     // at_cycle more than kMaxScheduleAheadCycles after the loop's current cycle
  kNotSchedulable = 15,  // clear_fault and shutdown act at once; they take no at_cycle
  kStopping = 16,  // the daemon stopped before the loop decided it (the control server says so at its stop)
  kTooManyWaiting = 17,  // the control server holds kMaxWaitingReplies commands the loop has not decided yet
  kCancelled = 18,       // a `cancel` took it out of the schedule before its cycle
};

// Scheduled commands (ControlCommand::has_at_cycle) wait in the loop's fixed-size schedule.
inline constexpr std::size_t kScheduleCapacity = 256;
inline constexpr std::uint64_t kMaxScheduleAheadCycles = 3'600'000;  // one hour at 1 kHz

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
    case OutcomeKind::kPending: return "pending";
    case OutcomeKind::kApplied: return "applied";
    case OutcomeKind::kRejected: return "rejected";
    case OutcomeKind::kNoChange: return "no change";
    case OutcomeKind::kScheduled: return "scheduled";
  }
  return "unknown";
}

// A reason's two words: its stable name in replies and run.json ("reason_code", e.g. "deadline_passed") and
// the operator-facing text (what is wrong and what to do). One switch, so that -Wswitch names a reason that
// lacks either.
struct ReasonWords {
  std::string_view code;
  std::string_view text;
};

[[nodiscard]] constexpr ReasonWords words_of(RejectReason r) {
  switch (r) {
    case RejectReason::kNone: return {"none", "none"};
    case RejectReason::kFaultLatched: return {"fault_latched", "a fault is latched; run clear-fault first"};
    case RejectReason::kFallen: return {"fallen", "the bicycle has fallen; run reset first"};
    case RejectReason::kNotRunning: return {"not_running", "only while RUNNING"};
    case RejectReason::kNotStarted:
      return {"not_started", "the loop is not ready yet (the drive is still enabling)"};
    case RejectReason::kEnableFailed:
      return {"enable_failed", "the drive did not enable; see the rig fault in the log"};
    case RejectReason::kBusy: return {"busy", "a clear-fault is already enabling the drive"};
    case RejectReason::kDeadlinePassed:
      return {"deadline_passed", "reached the loop after its deadline; dropped"};
    case RejectReason::kUnknownCommand: return {"unknown_command", "unknown command"};
    case RejectReason::kStillFaulty:
      return {"still_faulty", "the cause of the fault persists (the rig's measurements are not finite)"};
    case RejectReason::kHoming:
      return {"homing",
              "the handlebars are still moving to x0 after reset / clear-fault; retry when they are there"};
    case RejectReason::kDriveDisabled:
      return {"drive_disabled",
              "run.enable_drive = false: the drive stays disabled (no run, no fault reset of the drive)"};
    case RejectReason::kCyclePassed:
      return {"cycle_passed",
              "its at_cycle had already passed when the loop took it; dropped, never applied late"};
    case RejectReason::kScheduleFull:
      return {"schedule_full", "the loop's schedule is full (256 commands wait already); send fewer ahead"};
    case RejectReason::kTooFarAhead:
      return {"too_far_ahead", "at_cycle is more than 3600000 cycles (one hour) ahead of the loop"};
    case RejectReason::kNotSchedulable:
      return {"not_schedulable", "clear_fault and shutdown act at once and take no at_cycle"};
    case RejectReason::kStopping:
      return {"stopping", "the daemon stopped before the loop took it; never applied"};
    case RejectReason::kTooManyWaiting:
      return {"too_many_waiting", "too many commands are waiting for the loop's decision; send fewer ahead"};
    case RejectReason::kCancelled: return {"cancelled", "cancelled before its cycle; never applied"};
  }
  return {"unknown", "unknown"};
}

[[nodiscard]] constexpr std::string_view to_string(RejectReason r) { return words_of(r).text; }
[[nodiscard]] constexpr std::string_view reason_name(RejectReason r) { return words_of(r).code; }

}  // namespace bikesim::ipc
