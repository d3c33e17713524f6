#pragma once
// The single writer of the state ring (docs/design.md §7): the daemon's RT loop. create() is not RT (file
// system, mmap); publish(), update_counters() and heartbeat() are wait-free, allocation-free, syscall-free
// and noexcept.
#include <cstddef>
#include <cstdint>
#include <string>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/loop_counters.hpp"
#include "bikesim/ipc/result.hpp"
#include "bikesim/ipc/ring_layout.hpp"
#include "bikesim/ipc/ring_mapping.hpp"

namespace bikesim::ipc {

struct RingWriterOptions {
  std::size_t slot_count = 16384;       // power of two, >= 2 (16384 slots = 16.4 s at 1 kHz)
  std::uint64_t period_ns = 1'000'000;  // the loop period, recorded in the header (record --duration uses it)
  std::string group = "bikesim";        // chown to this group when it exists (empty: leave the group alone)
  unsigned mode = 0640;
  bool unlink_on_close = true;  // remove the file when the writer is destroyed (daemon exit)
};

class StateRingWriter {
 public:
  // Creates `path` with O_CREAT|O_EXCL|O_NOFOLLOW. Only a valid ring file (magic, ABI v1 layout) owned by
  // this process's uid whose writer is gone or closed it is unlinked and recreated (never truncated: old
  // readers keep their mapping). Everything else is left alone (docs/design.md §13): a file owned by a live
  // writer -> ErrorCode::kInUse naming the path and the pid (liveness = the pid exists with the same start
  // time; a hung daemon with a stale heartbeat still owns the motor, so it still counts as live); a file of
  // another uid -> kUntrustedOwner; an empty, short, zeroed or foreign file -> kBadMagic; another ABI ->
  // kIncompatibleVersion. Generation = max(previous generation + 1, CLOCK_REALTIME ns), so it also changes
  // across reboots.
  [[nodiscard]] static Result<StateRingWriter> create(const std::string& path,
                                                      const RingWriterOptions& options = {});

  // Move-only, by the rule of zero: the mapping (detail::RingMapping) is move-only; on destruction it marks
  // the ring closed, unlinks it if asked, and unmaps.

  // RT: publishes one sample (seqlock slot write, then head = k+1). Wait-free.
  void publish(const core::CycleRecord& record) noexcept;
  // RT: mirrors the loop counters into the header. Scalars every call; the latency histogram in chunks of
  // kHistogramChunkBins bins per call (the whole histogram is refreshed every 1024/128 = 8 calls), so the
  // cost is bounded to ~140 relaxed stores. Use update_counters_full() outside the RT path (e.g. at exit).
  void update_counters(const core::LoopCounters& counters) noexcept;
  void update_counters_full(const core::LoopCounters& counters) noexcept;
  // RT: liveness; pass CLOCK_MONOTONIC and CLOCK_REALTIME now (the loop already has them).
  void heartbeat(std::uint64_t monotonic_ns, std::uint64_t realtime_ns) noexcept;
  // Convenience (two clock_gettime calls, vDSO, no syscall on x86-64).
  void heartbeat_now() noexcept;

  // True once someone truncated the file under the mapping (any process with write access, root included):
  // the access that hit the missing pages raised SIGBUS, and the process-wide guard (mapping_guard.hpp)
  // mapped private zero pages over the ring instead of letting the process die. publish() keeps working into
  // them. RT-safe.
  [[nodiscard]] bool lost() const noexcept;
  // Not RT: after lost(), creates a new ring file at the path (a new generation; the truncated file is
  // removed if it is still ours) and maps it over the same address range, so the RT loop goes on publishing
  // without noticing. Readers see the new generation and reattach. A no-op when nothing was lost.
  [[nodiscard]] Result<void> recover();

  [[nodiscard]] std::uint64_t published() const noexcept { return next_; }
  [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }
  [[nodiscard]] std::size_t slot_count() const noexcept { return slot_count_; }
  [[nodiscard]] const std::string& path() const noexcept { return mapping_.path(); }

  static constexpr std::size_t kHistogramChunkBins = 128;

 private:
  StateRingWriter() = default;
  // Creates the ring file at `path` and maps it: a new mapping (at = nullptr), or over the old one
  // (recover()).
  [[nodiscard]] Result<void> map_new_file(const std::string& path, void* at,
                                          std::uint64_t previous_generation, std::uint64_t head);
  void init_header(unsigned char* bytes, bool construct, std::uint64_t head) noexcept;

  detail::RingMapping mapping_;
  RingHeader* header_ = nullptr;
  unsigned char* slots_ = nullptr;
  std::size_t slot_count_ = 0;
  std::uint64_t mask_ = 0;
  std::uint64_t next_ = 0;
  std::uint64_t generation_ = 0;
  std::size_t histogram_cursor_ = 0;
  RingWriterOptions options_;
};

}  // namespace bikesim::ipc
