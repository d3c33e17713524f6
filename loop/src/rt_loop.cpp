#include "bikesim/loop/rt_loop.hpp"

#include <algorithm>
#include <ctime>

namespace bikesim::loop {

namespace {

constexpr std::uint64_t kNsPerSec = 1'000'000'000ull;

std::uint64_t now_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * kNsPerSec + static_cast<std::uint64_t>(ts.tv_nsec);
}

timespec to_timespec(std::uint64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerSec);
  ts.tv_nsec = static_cast<long>(ns % kNsPerSec);
  return ts;
}

}  // namespace

RtLoop::RtLoop(Controller& controller, const LoopOptions& options, ipc::StateRingWriter* ring,
               ipc::CommandQueue* commands, ipc::OutcomeQueue* outcomes)
    : controller_(controller), options_(options), ring_(ring), commands_(commands), outcomes_(outcomes) {}

void RtLoop::publish_outcome(const ipc::CommandOutcome& outcome) {
  if (outcome.kind == ipc::OutcomeKind::kPending || outcomes_ == nullptr) return;
  if (!outcomes_->try_push(outcome)) ++outcomes_dropped_;
}

// The gate every command passes when the loop takes it off the queue (docs/design.md §14): past its deadline
// it is dropped; with an at_cycle it waits in the schedule (or is rejected when that cycle cannot be kept);
// otherwise the Controller decides it now.
void RtLoop::take_command(const ipc::ControlCommand& c, std::uint64_t now_ns, std::uint64_t cycle) {
  using ipc::RejectReason;
  ipc::CommandOutcome rejected{c.seq, cycle, ipc::OutcomeKind::kRejected, RejectReason::kNone};
  if (c.deadline_ns != 0 && now_ns > c.deadline_ns) {
    rejected.reason = RejectReason::kDeadlinePassed;
  } else if (c.kind == ipc::CommandKind::kCancel) {
    cancel(c, cycle);
    return;
  } else if (!c.has_at_cycle) {
    publish_outcome(controller_.apply(c));
    return;
  } else if (c.kind == ipc::CommandKind::kClearFault || c.kind == ipc::CommandKind::kShutdown) {
    rejected.reason = RejectReason::kNotSchedulable;
  } else if (c.at_cycle < cycle) {
    rejected.reason = RejectReason::kCyclePassed;
  } else if (c.at_cycle - cycle > ipc::kMaxScheduleAheadCycles) {
    rejected.reason = RejectReason::kTooFarAhead;
  } else if (!schedule_.insert(c)) {
    rejected.reason = RejectReason::kScheduleFull;
  } else {  // decided before the sample of its cycle; until then the client learns that it waits
    publish_outcome({c.seq, c.at_cycle, ipc::OutcomeKind::kScheduled, RejectReason::kNone});
    return;
  }
  publish_outcome(rejected);
}

// `cancel`: applied when it took its command out of the schedule (that one is then rejected, cancelled), no
// change when the command was not waiting there (already applied, or never scheduled).
void RtLoop::cancel(const ipc::ControlCommand& c, std::uint64_t cycle) {
  if (!schedule_.remove(c.cancel_seq)) {
    publish_outcome({c.seq, cycle, ipc::OutcomeKind::kNoChange, ipc::RejectReason::kNone});
    return;
  }
  publish_outcome({c.cancel_seq, cycle, ipc::OutcomeKind::kRejected, ipc::RejectReason::kCancelled});
  publish_outcome({c.seq, cycle, ipc::OutcomeKind::kApplied, ipc::RejectReason::kNone});
}

void RtLoop::publish_progress(const hal::RigFault& f) {
  progress_.cycles.store(counters_.cycles, std::memory_order_relaxed);
  progress_.overruns.store(counters_.overruns, std::memory_order_relaxed);
  progress_.rig_fault_kind.store(static_cast<std::uint8_t>(f.kind), std::memory_order_relaxed);
  progress_.rig_fault_a.store(f.a, std::memory_order_relaxed);
  progress_.rig_fault_b.store(f.b, std::memory_order_relaxed);
  progress_.rig_fault_c.store(f.c, std::memory_order_relaxed);
  progress_.outcomes_dropped.store(outcomes_dropped_, std::memory_order_relaxed);
  progress_.fault.store(static_cast<std::uint8_t>(controller_.fault_code()), std::memory_order_relaxed);
  // The state last, with release: a reader that sees FAULT also sees its fault details.
  progress_.state.store(static_cast<std::uint8_t>(controller_.state()), std::memory_order_release);
}

void RtLoop::record_latency(std::uint64_t latency_ns) {
  const std::uint64_t bin = std::min<std::uint64_t>(latency_ns / 1000, core::kLatencyHistogramBins - 1);
  ++counters_.latency_histogram_us[bin];
  counters_.max_latency_ns = std::max(counters_.max_latency_ns, latency_ns);
}

void RtLoop::run() {
  counters_.start_realtime_ns = now_ns(CLOCK_REALTIME);
  const std::uint64_t period = options_.period_ns;
  std::uint64_t deadline = now_ns(CLOCK_MONOTONIC) + period;
  int consecutive_overruns = 0;

  for (std::uint64_t k = 0; !stop_.load(std::memory_order_relaxed); ++k) {
    if (options_.max_cycles != 0 && k >= options_.max_cycles) break;
    const timespec wake = to_timespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) != 0) {
      // EINTR: a signal arrived; sleep again to the same absolute deadline.
    }
    const std::uint64_t woke = now_ns(CLOCK_MONOTONIC);
    const std::uint64_t latency = woke > deadline ? woke - deadline : 0;
    record_latency(latency);

    // Commands first so that an acknowledged command is visible in this cycle's sample.
    ipc::ControlCommand command;
    while (commands_ != nullptr && commands_->try_pop(command)) take_command(command, woke, k);
    while (schedule_.pop_due(k, command)) publish_outcome(controller_.apply(command));

    CycleTiming timing;
    timing.cycle = k;
    timing.wake_latency_us = static_cast<double>(latency) * 1e-3;
    timing.overruns_total = counters_.overruns;
    timing.stamp_realtime_ns = now_ns(CLOCK_REALTIME);
    controller_.cycle(timing);
    if (ipc::CommandOutcome resolved; controller_.take_resolved(resolved)) publish_outcome(resolved);
    if (hook_ != nullptr) hook_(hook_context_, k);

    const std::uint64_t done = now_ns(CLOCK_MONOTONIC);
    const std::uint64_t compute = done - woke;
    counters_.max_compute_ns = std::max(counters_.max_compute_ns, compute);
    ++counters_.cycles;

    // Overrun policy: skip the periods whose deadline already passed, keep the phase, count them.
    deadline += period;
    if (done >= deadline) {
      const std::uint64_t missed = (done - deadline) / period + 1;
      deadline += missed * period;
      counters_.overruns += missed;
      ++counters_.overrun_events;
      ++consecutive_overruns;
      if (consecutive_overruns >= options_.max_consecutive_overruns)
        controller_.enter_fault(core::FaultCode::kOverruns);
    } else {
      consecutive_overruns = 0;
    }

    if (ring_ != nullptr) {
      core::CycleRecord record = controller_.record();
      record.compute_us = static_cast<double>(compute) * 1e-3;
      record.overruns = counters_.overruns;
      ring_->publish(record);
      ring_->update_counters(counters_);
      ring_->heartbeat(done, timing.stamp_realtime_ns);
    }
    publish_progress(controller_.rig_fault());
    if (controller_.shutdown_requested()) break;
  }
  if (ring_ != nullptr) ring_->update_counters_full(counters_);
  progress_.finished.store(true, std::memory_order_release);
}

}  // namespace bikesim::loop
