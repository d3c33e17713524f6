#pragma once
// The daemon's non-RT supervision: signals, sd_notify STATUS and WATCHDOG (only while the RT loop makes
// progress), state-change logging. Runs on the main thread while the RT loop runs on its own.
#include <cstdint>

#include "bikesim/core/run_state.hpp"
#include "bikesim/hal/rig.hpp"
#include "bikesim/loop/rt_loop.hpp"
#include "systemd_notify.hpp"

namespace bikesim::daemon {

using loop::LoopProgress;
using loop::RtLoop;

struct SupervisorResult {
  int signal = 0;  // the signal that ended the run (0: the loop ended by itself)
};

// Blocks until the loop finished or a termination signal arrived (then stops the loop and waits for it to
// finish). The caller must have blocked those signals in every thread (block_termination_signals()). Logs
// state changes, with the text of the rig's latched fault (made here, off the RT thread, by rig.describe()).
SupervisorResult supervise(RtLoop& loop, SystemdNotifier& notifier, const hal::Rig& rig);

// Waits (supervisor thread) until the loop has left CONFIGURING (the drive's enable at boot) or a termination
// signal arrived: the state then (READY/RUNNING: enabled; FAULT: the enable failed), or STOPPED after a
// signal (in `signal`) or when the loop ended.
core::RunState await_enabled(const RtLoop& loop, int& signal);

// Every asynchronous signal whose default action ends the process goes through the clean stop: SIGTERM,
// SIGINT, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ, SIGIO, SIGPWR,
// SIGSTKFLT and the real-time signals are blocked in the calling thread (threads created afterwards inherit
// the mask) and taken by sigtimedwait in supervise(); SIGPIPE is ignored (a write to a closed socket or pipe
// returns EPIPE). Call it first, before any thread exists. The synchronous fault signals (SEGV, BUS, ILL,
// FPE, ABRT, SYS, TRAP) keep their default.
void block_termination_signals();

}  // namespace bikesim::daemon
