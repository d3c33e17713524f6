#pragma once
// Process and thread set-up for the RT loop (docs/design.md §4): memory locked and pre-faulted, SCHED_FIFO
// with the configured priority and CPU affinity. Not RT itself: runs once before the loop.
#include <string>

namespace bikesim::loop {

// The RT thread's set-up (bikesimd's [loop] section; loop::rt_setup_config() in
// bikesim/loop/from_config.hpp).
struct RtSetupConfig {
  int priority = 0;            // SCHED_FIFO priority [1, 99]
  int cpu = -1;                // CPU to pin the RT thread to; -1 = no affinity
  int prefault_stack_kib = 0;  // stack pre-faulted before the loop
  int prefault_heap_mib = 0;   // heap pre-faulted and kept
};

struct RtSetupResult {
  bool memory_locked = false;        // mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  bool realtime_scheduling = false;  // SCHED_FIFO applied to the calling thread
  bool affinity = false;             // pinned to loop.cpu (or no pinning asked)
  std::string problems;              // what failed and why ("" when everything worked)
  [[nodiscard]] bool complete() const { return memory_locked && realtime_scheduling && affinity; }
};

// Process-wide, before any thread that must not be paged out starts: mallopt (no trimming, no mmap'd chunks),
// pre-faulted heap, mlockall.
RtSetupResult prepare_process_memory(const RtSetupConfig& loop);
// On the RT thread itself: pre-faults its stack, sets SCHED_FIFO + priority and the CPU affinity.
RtSetupResult prepare_rt_thread(const RtSetupConfig& loop);

// True when the running kernel is PREEMPT_RT (/sys/kernel/realtime = 1).
bool kernel_is_preempt_rt();

}  // namespace bikesim::loop
