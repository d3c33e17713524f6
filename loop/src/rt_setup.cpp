#include "bikesim/loop/rt_setup.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

namespace bikesim::loop {

namespace {

void append(std::string& problems, const std::string& what) {
  if (!problems.empty()) problems += "; ";
  problems += what;
}

// Touch `kib` KiB of this thread's stack so the pages exist (and are locked) before the loop runs.
// NOLINTNEXTLINE(misc-no-recursion): the recursion is the point (one stack chunk a level), bounded by kib
__attribute__((noinline)) void prefault_stack(int kib) {
  // A VLA-free way: a fixed chunk per recursion level, bounded by the requested size.
  volatile unsigned char chunk[16 * 1024];
  for (std::size_t i = 0; i < sizeof(chunk); i += 4096) chunk[i] = 0;
  if (kib > 16) prefault_stack(kib - 16);
  (void)chunk[0];
}

}  // namespace

bool kernel_is_preempt_rt() {
  std::ifstream f("/sys/kernel/realtime");
  int value = 0;
  return f >> value && value == 1;
}

RtSetupResult prepare_process_memory(const RtSetupConfig& loop) {
  RtSetupResult r;
  // Keep freed memory in the process (no trim), and serve large blocks from the heap, not fresh mmaps, so
  // that nothing the loop touches later page-faults (cactus-rt and the RT wiki's "HOWTO build a simple RT
  // application").
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_MMAP_MAX, 0);
#if defined(__SANITIZE_ADDRESS__)
  // ASan reserves terabytes of shadow memory: lock pages only as they are touched, or mlockall would try to
  // populate all of it.
  constexpr int kLockFlags = MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT;
#else
  constexpr int kLockFlags = MCL_CURRENT | MCL_FUTURE;
#endif
  if (mlockall(kLockFlags) == 0) {
    r.memory_locked = true;
  } else {
    append(r.problems, std::string("mlockall: ") + std::strerror(errno) +
                           " (needs CAP_IPC_LOCK or LimitMEMLOCK=infinity)");
  }
  if (loop.prefault_heap_mib > 0) {
    const std::size_t bytes = static_cast<std::size_t>(loop.prefault_heap_mib) << 20;
    std::vector<unsigned char> block(bytes);
    for (std::size_t i = 0; i < bytes; i += 4096) block[i] = 1;  // touched, then freed back to the kept heap
  }
  r.realtime_scheduling = true;  // not this function's job
  r.affinity = true;
  return r;
}

RtSetupResult prepare_rt_thread(const RtSetupConfig& loop) {
  RtSetupResult r;
  r.memory_locked = true;  // process-wide, see prepare_process_memory
  prefault_stack(loop.prefault_stack_kib);
  sched_param param{};
  param.sched_priority = loop.priority;
  if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); e == 0) {
    r.realtime_scheduling = true;
  } else {
    append(r.problems, std::string("SCHED_FIFO priority ") + std::to_string(loop.priority) + ": " +
                           std::strerror(e) + " (needs CAP_SYS_NICE or LimitRTPRIO)");
  }
  if (loop.cpu < 0) {
    r.affinity = true;
  } else {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(loop.cpu), &set);
    if (const int e = pthread_setaffinity_np(pthread_self(), sizeof(set), &set); e == 0) {
      r.affinity = true;
    } else {
      append(r.problems,
             std::string("CPU affinity to ") + std::to_string(loop.cpu) + ": " + std::strerror(e));
    }
  }
  return r;
}

}  // namespace bikesim::loop
