#pragma once
// The daemon's non-RT supervision: signals, sd_notify STATUS and WATCHDOG (only while the RT loop makes progress),
// state-change logging. Runs on the main thread while the RT loop runs on its own.
#include <cstdint>

#include "bikesim/daemon/rt_loop.hpp"
#include "systemd_notify.hpp"

namespace bikesim::daemon {

struct SupervisorResult {
  int signal = 0;  // the signal that ended the run (0: the loop ended by itself)
};

// Blocks until the loop finished or SIGTERM/SIGINT arrived (then stops the loop and waits for it to finish).
// The caller must have blocked those signals in every thread (block_termination_signals()).
SupervisorResult supervise(RtLoop& loop, SystemdNotifier& notifier);

// Blocks every asynchronous terminating signal (TERM, INT, HUP, QUIT, USR1, USR2, ALRM, VTALRM, PROF, XCPU, XFSZ, IO,
// PWR, STKFLT, the real-time signals) in the calling thread, so that supervise() takes each through the clean stop;
// threads created afterwards inherit the mask, so call it before any thread exists. Ignores SIGPIPE. The synchronous
// fault signals (SEGV, BUS, ILL, FPE, ABRT, SYS, TRAP) keep their default action.
void block_termination_signals();

}  // namespace bikesim::daemon
