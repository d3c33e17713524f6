#pragma once
// What each state allows: the one table of docs/design.md §15 (state x command -> apply / no change /
// rejected with a reason). The Controller consults it before it acts on a command, so the reply and the
// effect cannot disagree. Two cells depend on more than the state (written in §15 too): set_speed to the
// speed already in effect is "no change", and clear_fault in FAULT is decided when the drive has enabled
// (pending, then applied or rejected).
#include <array>
#include <cstddef>

#include "bikesim/core/run_state.hpp"
#include "bikesim/ipc/command_outcome.hpp"
#include "bikesim/ipc/control_command.hpp"

namespace bikesim::ipc {

enum class Verdict : std::uint8_t { kApply, kNoChange, kReject };

struct TableCell {
  Verdict verdict = Verdict::kReject;
  RejectReason reason = RejectReason::kNone;
};

namespace table_detail {
inline constexpr TableCell A{Verdict::kApply, RejectReason::kNone};
inline constexpr TableCell N{Verdict::kNoChange, RejectReason::kNone};
inline constexpr TableCell RF{Verdict::kReject, RejectReason::kFaultLatched};
inline constexpr TableCell RN{Verdict::kReject, RejectReason::kNotRunning};
inline constexpr TableCell RS{Verdict::kReject, RejectReason::kNotStarted};
inline constexpr TableCell RL{Verdict::kReject, RejectReason::kFallen};

// Columns: the rows of the state table. INIT, CONFIGURING and STOPPED share the "not started" column.
enum Column : std::size_t {
  kColStarting,
  kColReady,
  kColRunning,
  kColPaused,
  kColFallen,
  kColFault,
  kColumns
};

// Rows in CommandKind order (kNone .. kShutdown).
inline constexpr std::array<std::array<TableCell, kColumns>, 8> kTable{{
    //  starting ready running paused fallen fault
    {{RS, RS, RS, RS, RS, RS}},  // kNone (never sent; rejected as unknown below)
    {{A, A, A, A, A, A}},        // kSetSpeed (no change if the speed is already in effect)
    {{RS, A, A, A, A, RF}},      // kReset
    {{RS, N, A, N, N, N}},       // kPause
    {{RS, A, N, A, RL, RF}},     // kResume
    {{RS, RN, A, RN, RN, RF}},   // kPerturb
    {{N, N, N, N, N, A}},        // kClearFault (decided when the drive has enabled)
    {{A, A, A, A, A, A}},        // kShutdown
}};

constexpr Column column_of(core::RunState s) {
  switch (s) {
    case core::RunState::kReady: return kColReady;
    case core::RunState::kRunning: return kColRunning;
    case core::RunState::kPaused: return kColPaused;
    case core::RunState::kFallen: return kColFallen;
    case core::RunState::kFault: return kColFault;
    case core::RunState::kInit:
    case core::RunState::kConfiguring:
    case core::RunState::kStopped: return kColStarting;
  }
  return kColStarting;
}
}  // namespace table_detail

[[nodiscard]] constexpr TableCell allowed(core::RunState state, CommandKind kind) {
  const auto row = static_cast<std::size_t>(kind);
  if (kind == CommandKind::kNone || row >= table_detail::kTable.size()) {
    return {Verdict::kReject, RejectReason::kUnknownCommand};
  }
  return table_detail::kTable[row][table_detail::column_of(state)];
}

}  // namespace bikesim::ipc
