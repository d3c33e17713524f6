#include "supervisor.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <time.h>

#include <chrono>

#include "bikesim/core/run_state.hpp"
#include "ring_keeper.hpp"

namespace bikesim::daemon {

namespace {

sigset_t termination_set() {
  sigset_t set;
  sigemptyset(&set);
  // Every asynchronous signal whose default action ends the process goes through the clean stop.
  for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU,
                  SIGXFSZ, SIGIO, SIGPWR, SIGSTKFLT}) {
    sigaddset(&set, sig);
  }
  // SIGRTMIN is above the real-time signals glibc keeps for itself (thread cancellation, setxid).
  for (int sig = SIGRTMIN; sig <= SIGRTMAX; ++sig) sigaddset(&set, sig);
  return set;
}

void log_state(core::RunState state, core::FaultCode fault, const std::string& rig_fault) {
  if (state == core::RunState::kFault) {
    spdlog::error("state {} ({}{}{}): motor stopped, drive disabled; `bikesimctl clear-fault` to recover",
                  core::to_string(state), core::to_string(fault), rig_fault.empty() ? "" : ": ", rig_fault);
  } else if (state == core::RunState::kFallen) {
    spdlog::warn(
        "state FALLEN: the virtual bicycle fell (|roll| beyond safety.fall_roll_deg); handlebars held; "
        "`bikesimctl reset` to restart");
  } else {
    spdlog::info("state {}", core::to_string(state));
  }
}

std::string status_line(const LoopProgress& p) {
  const auto state = static_cast<core::RunState>(p.state.load(std::memory_order_relaxed));
  const auto fault = static_cast<core::FaultCode>(p.fault.load(std::memory_order_relaxed));
  std::string line =
      fmt::format("{} cycles={} overruns={}", core::to_string(state),
                  p.cycles.load(std::memory_order_relaxed), p.overruns.load(std::memory_order_relaxed));
  if (fault != core::FaultCode::kNone) line += fmt::format(" fault=\"{}\"", core::to_string(fault));
  return line;
}

}  // namespace

void block_termination_signals() {
  const sigset_t set = termination_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a write to a closed socket or pipe returns EPIPE instead of ending the daemon
}

core::RunState await_enabled(const RtLoop& loop, int& signal) {
  const sigset_t set = termination_set();
  const LoopProgress& progress = loop.progress();
  signal = 0;
  while (!progress.finished.load(std::memory_order_acquire)) {
    const auto state = static_cast<core::RunState>(progress.state.load(std::memory_order_acquire));
    if (state != core::RunState::kConfiguring && state != core::RunState::kInit) return state;
    const timespec wait{0, 5'000'000};
    if (const int sig = sigtimedwait(&set, nullptr, &wait); sig > 0) {
      signal = sig;
      spdlog::info("received signal {} ({}) while the drive enabled: stopping", sig, strsignal(sig));
      return core::RunState::kStopped;
    }
  }
  return core::RunState::kStopped;
}

SupervisorResult supervise(RtLoop& loop, SystemdNotifier& notifier, const hal::Rig& rig) {
  using Clock = std::chrono::steady_clock;
  const sigset_t set = termination_set();
  const LoopProgress& progress = loop.progress();
  SupervisorResult result;
  // Ping at half the watchdog period, but only when the loop advanced since the previous ping: a stuck RT
  // loop stops the pings and systemd kills and restarts the service (WatchdogSec).
  const auto ping_every = std::chrono::microseconds(notifier.watchdog_usec() / 2);
  auto next_ping = Clock::now();
  auto next_status = Clock::now();
  std::uint64_t cycles_at_ping = 0;
  auto last_state = static_cast<core::RunState>(0xff);
  auto last_fault = core::FaultCode::kNone;
  bool stop_requested = false;

  while (!progress.finished.load(std::memory_order_acquire)) {
    const timespec wait{0, 20'000'000};
    const int sig = sigtimedwait(&set, nullptr, &wait);
    if (sig > 0 && !stop_requested) {
      result.signal = sig;
      stop_requested = true;
      spdlog::info("received signal {} ({}): stopping", sig, strsignal(sig));
      loop.stop();
    }
    const auto state = static_cast<core::RunState>(progress.state.load(std::memory_order_acquire));
    const auto fault = static_cast<core::FaultCode>(progress.fault.load(std::memory_order_relaxed));
    if (state != last_state || fault != last_fault) {
      const hal::RigFault rig_fault = progress.rig_fault();
      log_state(state, fault,
                rig_fault.kind == hal::RigFaultKind::kNone ? std::string() : rig.describe(rig_fault));
      last_state = state;
      last_fault = fault;
    }
    if (ipc::StateRingWriter* ring = loop.ring()) keep_ring(*ring);
    const auto now = Clock::now();
    if (notifier.watchdog_usec() > 0 && now >= next_ping) {
      const std::uint64_t cycles = progress.cycles.load(std::memory_order_relaxed);
      if (cycles != cycles_at_ping) {
        notifier.watchdog();
        cycles_at_ping = cycles;
        next_ping = now + ping_every;
      }
    }
    if (now >= next_status) {
      notifier.status(status_line(progress));
      next_status = now + std::chrono::seconds(1);
    }
  }
  return result;
}

}  // namespace bikesim::daemon
