// State ring vs. the baseline a user might otherwise pick: a ring of the same CycleRecord slots in shared
// memory protected by one pthread_mutex_t (PTHREAD_PROCESS_SHARED). Same run, same machine, same payload.
//   publish/<readers>: per-publish cost (each publish timed with steady_clock; p50/p99/max as counters; the
//                      timer's own cost is reported by BM_TimerOverhead) with 0 or 4 reader PROCESSES
//                      spinning on the ring (readers copy at their cursor like `bikesimctl record`).
//   drain:             reader throughput: copying a full ring of 16384 samples out (no writer running).
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "bikesim/ipc/state_ring_reader.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"

using namespace bikesim;
using namespace bikesim::ipc;

namespace {

constexpr std::size_t kSlots = 16384;

core::CycleRecord sample(std::uint64_t k) {
  core::CycleRecord r;
  r.cycle = k;
  r.t_s = static_cast<double>(k) * 1e-3;
  r.phi_rad = 0.001 * static_cast<double>(k % 1000);
  return r;
}

std::string bench_path(const char* tag) {
  return "/dev/shm/bikesim-bench-" + std::string(tag) + "-" + std::to_string(getpid());
}

// A ring writer at `path`; when it cannot be made, the benchmark is skipped with the error (and nothing
// returned).
std::optional<StateRingWriter> bench_writer(benchmark::State& state, const std::string& path,
                                            std::size_t slot_count) {
  RingWriterOptions opt;
  opt.slot_count = slot_count;
  auto w = StateRingWriter::create(path, opt);
  if (!w) {
    state.SkipWithError(w.error().message.c_str());
    return std::nullopt;
  }
  return std::move(w.value());
}

// --- baseline: mutex-protected ring in shared memory
struct MutexRing {
  pthread_mutex_t mutex;
  std::uint64_t head;
  core::CycleRecord slots[kSlots];
};

MutexRing* create_mutex_ring() {
  void* p = mmap(nullptr, sizeof(MutexRing), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return nullptr;
  auto* ring = static_cast<MutexRing*>(p);
  std::memset(static_cast<void*>(ring), 0, sizeof(MutexRing));
  pthread_mutexattr_t attr;
  pthread_mutexattr_init(&attr);
  pthread_mutexattr_setpshared(&attr, PTHREAD_PROCESS_SHARED);
  pthread_mutex_init(&ring->mutex, &attr);
  pthread_mutexattr_destroy(&attr);
  return ring;
}

void mutex_publish(MutexRing* ring, const core::CycleRecord& r) {
  pthread_mutex_lock(&ring->mutex);
  ring->slots[ring->head % kSlots] = r;
  ++ring->head;
  pthread_mutex_unlock(&ring->mutex);
}

// Reader of the baseline: lock, copy the slot at its cursor (or skip ahead when lapped), unlock.
bool mutex_read_next(MutexRing* ring, std::uint64_t& cursor, core::CycleRecord& out) {
  pthread_mutex_lock(&ring->mutex);
  const std::uint64_t head = ring->head;
  bool ok = false;
  if (cursor < head) {
    if (head - cursor > kSlots) cursor = head - kSlots;
    out = ring->slots[cursor % kSlots];
    ++cursor;
    ok = true;
  }
  pthread_mutex_unlock(&ring->mutex);
  return ok;
}

// Reader processes (fork without exec: only this file's code runs in them; killed at the end).
struct Readers {
  std::vector<pid_t> pids;
  ~Readers() {
    for (pid_t p : pids) kill(p, SIGKILL);
    for (pid_t p : pids) waitpid(p, nullptr, 0);
  }
};

void spawn_ring_readers(Readers& readers, int n, const std::string& path) {
  for (int i = 0; i < n; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      auto r = StateRingReader::attach(path);
      if (!r) _exit(1);
      core::CycleRecord rec;
      for (;;) benchmark::DoNotOptimize(r->read_next(rec));
    }
    readers.pids.push_back(pid);
  }
}

void spawn_mutex_readers(Readers& readers, int n, MutexRing* ring) {
  for (int i = 0; i < n; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      std::uint64_t cursor = 0;
      core::CycleRecord rec;
      for (;;) benchmark::DoNotOptimize(mutex_read_next(ring, cursor, rec));
    }
    readers.pids.push_back(pid);
  }
}

// Times each call of `op` individually; reports p50/p99/max [ns].
template <class Op>
void timed_loop(benchmark::State& state, Op op) {
  std::vector<std::uint32_t> ns;
  ns.reserve(1 << 22);
  std::uint64_t k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    op(k++);
    const auto t1 = std::chrono::steady_clock::now();
    if (ns.size() < ns.capacity()) {
      ns.push_back(static_cast<std::uint32_t>(std::min<std::int64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count(), UINT32_MAX)));
    }
  }
  if (ns.empty()) return;
  std::sort(ns.begin(), ns.end());
  state.counters["p50_ns"] = ns[ns.size() / 2];
  state.counters["p99_ns"] = ns[ns.size() * 99 / 100];
  state.counters["p999_ns"] = ns[ns.size() * 999 / 1000];
  state.counters["max_ns"] = ns.back();
}

void BM_TimerOverhead(benchmark::State& state) {
  timed_loop(state, [](std::uint64_t k) { benchmark::DoNotOptimize(k); });
}

void BM_RingPublish(benchmark::State& state) {
  const std::string path = bench_path("ring");
  auto w = bench_writer(state, path, kSlots);
  if (!w) return;
  Readers readers;
  spawn_ring_readers(readers, static_cast<int>(state.range(0)), path);
  usleep(100'000);  // let the readers attach
  timed_loop(state, [&](std::uint64_t k) { w->publish(sample(k)); });
  state.SetItemsProcessed(state.iterations());
}

void BM_MutexRingPublish(benchmark::State& state) {
  MutexRing* ring = create_mutex_ring();
  if (ring == nullptr) {
    state.SkipWithError("mmap failed");
    return;
  }
  {
    Readers readers;
    spawn_mutex_readers(readers, static_cast<int>(state.range(0)), ring);
    usleep(100'000);
    timed_loop(state, [&](std::uint64_t k) { mutex_publish(ring, sample(k)); });
  }
  state.SetItemsProcessed(state.iterations());
  munmap(ring, sizeof(MutexRing));
}

// Writer-side extras of the RT cycle: counters mirror and heartbeat.
void BM_RingUpdateCountersAndHeartbeat(benchmark::State& state) {
  const std::string path = bench_path("counters");
  auto w = bench_writer(state, path, RingWriterOptions{}.slot_count);
  if (!w) return;
  core::LoopCounters c;
  std::uint64_t now = 1;
  for (auto _ : state) {
    ++c.cycles;
    ++c.latency_histogram_us[c.cycles % 50];
    w->update_counters(c);
    ++now;
    w->heartbeat(now, now);
  }
}

void BM_RingDrain(benchmark::State& state) {
  const std::string path = bench_path("drain");
  auto w = bench_writer(state, path, kSlots);
  if (!w) return;
  for (std::uint64_t k = 0; k < kSlots; ++k) w->publish(sample(k));
  auto r = StateRingReader::attach(path);
  core::CycleRecord rec;
  std::uint64_t got = 0;
  for (auto _ : state) {
    r->seek_to_oldest();
    while (r->read_next(rec).status != ReadStatus::kEmpty) ++got;
    benchmark::DoNotOptimize(rec);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(got));
  state.SetBytesProcessed(static_cast<std::int64_t>(got * sizeof(core::CycleRecord)));
}

void BM_MutexRingDrain(benchmark::State& state) {
  MutexRing* ring = create_mutex_ring();
  for (std::uint64_t k = 0; k < kSlots; ++k) mutex_publish(ring, sample(k));
  core::CycleRecord rec;
  std::uint64_t got = 0;
  for (auto _ : state) {
    std::uint64_t cursor = ring->head - kSlots + 1;
    while (mutex_read_next(ring, cursor, rec)) ++got;
    benchmark::DoNotOptimize(rec);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(got));
  state.SetBytesProcessed(static_cast<std::int64_t>(got * sizeof(core::CycleRecord)));
  munmap(ring, sizeof(MutexRing));
}

}  // namespace

BENCHMARK(BM_TimerOverhead);
BENCHMARK(BM_RingPublish)->ArgName("readers")->Arg(0)->Arg(4)->MinTime(1.0);
BENCHMARK(BM_MutexRingPublish)->ArgName("readers")->Arg(0)->Arg(4)->MinTime(1.0);
BENCHMARK(BM_RingUpdateCountersAndHeartbeat);
BENCHMARK(BM_RingDrain);
BENCHMARK(BM_MutexRingDrain);

BENCHMARK_MAIN();
