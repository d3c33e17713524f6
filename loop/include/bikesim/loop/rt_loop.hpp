#pragma once
// The 1 kHz real-time loop (docs/design.md §4): absolute deadlines on CLOCK_MONOTONIC (clock_nanosleep
// TIMER_ABSTIME), overrun policy "skip missed periods, keep phase, count them" (as cyclictest and
// ros2_control), per-cycle timing (wake-up latency, compute time, histogram), the sample of each cycle into
// the state ring, and the control commands drained from the SPSC queue. It talks to other threads only
// through atomics, the ring and the queue.
#include <atomic>
#include <cstdint>

#include "bikesim/core/loop_counters.hpp"
#include "bikesim/ipc/command_outcome.hpp"
#include "bikesim/ipc/control_command.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"
#include "bikesim/loop/command_schedule.hpp"
#include "bikesim/loop/controller.hpp"

namespace bikesim::loop {

// What other threads may read while the loop runs (relaxed atomics; the supervisor polls them).
struct LoopProgress {
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint8_t> state{0};  // core::RunState
  std::atomic<std::uint8_t> fault{0};  // core::FaultCode
  std::atomic<std::uint64_t> overruns{0};
  // The rig's latched fault (hal::RigFault), for the supervisor to describe off the RT thread.
  std::atomic<std::uint8_t> rig_fault_kind{0};
  std::atomic<std::uint32_t> rig_fault_a{0}, rig_fault_b{0}, rig_fault_c{0};
  std::atomic<std::uint64_t> outcomes_dropped{
      0};  // the outcome queue was full (the control thread fell behind)
  std::atomic<bool> finished{false};

  [[nodiscard]] hal::RigFault rig_fault() const {
    return {static_cast<hal::RigFaultKind>(rig_fault_kind.load(std::memory_order_relaxed)),
            rig_fault_a.load(std::memory_order_relaxed), rig_fault_b.load(std::memory_order_relaxed),
            rig_fault_c.load(std::memory_order_relaxed)};
  }
};

struct LoopOptions {
  std::uint64_t period_ns = 1'000'000;
  std::uint64_t max_cycles = 0;  // 0: until stop() or a shutdown command
  int max_consecutive_overruns = 20;
};

class RtLoop {
 public:
  // `ring`, `commands` and `outcomes` may be null (tests, tools). Each command's outcome (applied / rejected
  // / no change; pending ones when they resolve; scheduled ones at their cycle) is pushed to `outcomes`. A
  // command past its deadline_ns is rejected, never applied; one with at_cycle is applied before that cycle's
  // sample.
  RtLoop(Controller& controller, const LoopOptions& options, ipc::StateRingWriter* ring,
         ipc::CommandQueue* commands, ipc::OutcomeQueue* outcomes = nullptr);

  // Runs on the calling thread until stop(), a shutdown command or max_cycles. RT-safe after entry.
  void run();
  void stop() { stop_.store(true, std::memory_order_relaxed); }

  [[nodiscard]] const LoopProgress& progress() const { return progress_; }
  // The ring the loop publishes to (nullptr: none), for the non-RT side's upkeep (ring_keeper.hpp).
  [[nodiscard]] ipc::StateRingWriter* ring() const { return ring_; }
  // Valid after run() returned (or from the loop thread).
  [[nodiscard]] const core::LoopCounters& counters() const { return counters_; }
  // Test hook: called on the loop thread after each cycle's compute (e.g. to stall the loop). Not for
  // production.
  void set_cycle_hook(void (*hook)(void*, std::uint64_t), void* context) {
    hook_ = hook;
    hook_context_ = context;
  }

 private:
  void record_latency(std::uint64_t latency_ns);
  void publish_outcome(const ipc::CommandOutcome& outcome);
  void take_command(const ipc::ControlCommand& command, std::uint64_t now_ns, std::uint64_t cycle);
  void cancel(const ipc::ControlCommand& command, std::uint64_t cycle);
  void publish_progress(const hal::RigFault& rig_fault);

  Controller& controller_;
  LoopOptions options_;
  ipc::StateRingWriter* ring_;
  ipc::CommandQueue* commands_;
  ipc::OutcomeQueue* outcomes_;
  std::atomic<bool> stop_{false};
  LoopProgress progress_;
  CommandSchedule schedule_;
  std::uint64_t outcomes_dropped_ = 0;
  core::LoopCounters counters_{};
  void (*hook_)(void*, std::uint64_t) = nullptr;
  void* hook_context_ = nullptr;
};

}  // namespace bikesim::loop
