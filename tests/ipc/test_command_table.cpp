// The state table of docs/design.md §15 (ipc/command_table.hpp): the cells the issue names and the rules that
// hold for every state.
#include <doctest/doctest.h>

#include "bikesim/ipc/command_table.hpp"

using namespace bikesim;
using core::RunState;
using ipc::CommandKind;
using ipc::RejectReason;
using ipc::Verdict;

namespace {
constexpr RunState kStates[] = {RunState::kInit,    RunState::kConfiguring, RunState::kReady,
                                RunState::kRunning, RunState::kPaused,      RunState::kFallen,
                                RunState::kFault,   RunState::kStopped};
bool is(ipc::TableCell c, Verdict v, RejectReason r = RejectReason::kNone) {
  return c.verdict == v && c.reason == r;
}
}  // namespace

TEST_CASE("clear-fault and resume while RUNNING are no change, not applied") {
  CHECK(is(ipc::allowed(RunState::kRunning, CommandKind::kClearFault), Verdict::kNoChange));
  CHECK(is(ipc::allowed(RunState::kRunning, CommandKind::kResume), Verdict::kNoChange));
  CHECK(is(ipc::allowed(RunState::kPaused, CommandKind::kPause), Verdict::kNoChange));
}

TEST_CASE("the recovery path: FAULT allows clear-fault, FALLEN allows reset, then resume") {
  CHECK(is(ipc::allowed(RunState::kFault, CommandKind::kClearFault), Verdict::kApply));
  CHECK(
      is(ipc::allowed(RunState::kFault, CommandKind::kReset), Verdict::kReject, RejectReason::kFaultLatched));
  CHECK(is(ipc::allowed(RunState::kFault, CommandKind::kResume), Verdict::kReject,
           RejectReason::kFaultLatched));
  CHECK(is(ipc::allowed(RunState::kFallen, CommandKind::kResume), Verdict::kReject, RejectReason::kFallen));
  CHECK(is(ipc::allowed(RunState::kFallen, CommandKind::kReset), Verdict::kApply));
  CHECK(is(ipc::allowed(RunState::kReady, CommandKind::kResume), Verdict::kApply));
}

TEST_CASE("every state: shutdown applies, clear-fault acts only in FAULT, perturb only while RUNNING") {
  for (RunState s : kStates) {
    CAPTURE(core::to_string(s));
    CHECK(is(ipc::allowed(s, CommandKind::kShutdown), Verdict::kApply));
    CHECK(ipc::allowed(s, CommandKind::kClearFault).verdict ==
          (s == RunState::kFault ? Verdict::kApply : Verdict::kNoChange));
    CHECK((ipc::allowed(s, CommandKind::kPerturb).verdict == Verdict::kApply) == (s == RunState::kRunning));
    CHECK(is(ipc::allowed(s, CommandKind::kNone), Verdict::kReject, RejectReason::kUnknownCommand));
    CHECK(is(ipc::allowed(s, static_cast<CommandKind>(99)), Verdict::kReject, RejectReason::kUnknownCommand));
    // A rejection always carries a reason; the others never do.
    for (int k = 1; k <= 7; ++k) {
      const ipc::TableCell c = ipc::allowed(s, static_cast<CommandKind>(k));
      CHECK((c.verdict == Verdict::kReject) == (c.reason != RejectReason::kNone));
    }
  }
}
