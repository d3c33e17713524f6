#pragma once
// A read-only reader of the state ring (O_RDONLY, PROT_READ): it can neither slow down nor corrupt the
// writer. Each reader has its own cursor; samples overwritten before they were read are counted exactly as
// lost.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/loop_counters.hpp"
#include "bikesim/ipc/result.hpp"
#include "bikesim/ipc/ring_layout.hpp"
#include "bikesim/ipc/ring_mapping.hpp"

namespace bikesim::ipc {

struct RingReaderOptions {
  // attach() fails with kStale when the heartbeat is older than this or the writer's process is gone (pid and
  // start time, docs/design.md §13); zero disables both checks (post-mortem reads). The owner check is always
  // on.
  std::chrono::nanoseconds max_heartbeat_age = std::chrono::seconds(2);
  // attach() keeps retrying kMissing / kNotReady for this long (a daemon that is just starting).
  std::chrono::milliseconds wait_for_writer = std::chrono::milliseconds(0);
  // Where the cursor starts: the next sample to be published (default) or the oldest sample still in the
  // ring.
  bool from_oldest = false;
};

enum class ReadStatus {
  kOk,      // `out` holds the next sample (index cursor()-1)
  kEmpty,   // nothing new; `out` untouched
  kLapped,  // the writer overwrote samples before they were read: `lost` of them skipped; call again
  kTorn,    // the slot was overwritten while being copied: rejected, counted as 1 lost; call again
};

struct ReadResult {
  ReadStatus status = ReadStatus::kEmpty;
  std::uint64_t lost = 0;  // samples skipped by this call
};

// What check() finds about the writer.
enum class WriterLiveness {
  kAlive,      // heartbeat fresh, same file still at the path
  kClosed,     // the writer closed the ring cleanly (daemon exited; file kept)
  kStale,      // heartbeat older than the configured age (daemon dead or hung)
  kRemoved,    // the path no longer exists (daemon exited cleanly)
  kRestarted,  // another file (a new generation) is at the path now: reattach
  kTruncated,  // someone truncated the file under this reader: its mapping now reads zeros; reattach
  kGone,       // the writer's process no longer exists (killed: its heartbeat may still look fresh)
};

[[nodiscard]] std::string_view to_string(ReadStatus s);
[[nodiscard]] std::string_view to_string(WriterLiveness s);

class StateRingReader {
 public:
  // Hook called between the payload copy and the sequence re-check; only for tests (torn-read injection).
  using CopyHook = void (*)(void* context);

  // Refuses (kUntrustedOwner) a file whose owner is not the daemon's user (ring_owner.hpp), before reading
  // it.
  [[nodiscard]] static Result<StateRingReader> attach(const std::string& path,
                                                      const RingReaderOptions& options = {});

  // Move-only, by the rule of zero: the mapping (detail::RingMapping) is move-only and unmaps itself.

  // The next sample after the cursor; never blocks, never writes to the ring.
  ReadResult read_next(core::CycleRecord& out) noexcept;
  // The newest published sample (does not move the cursor). False if nothing was published yet (or torn 8
  // times).
  bool latest(core::CycleRecord& out) const noexcept;
  // Loop counters mirrored in the header (scalars current, histogram refreshed every few cycles).
  [[nodiscard]] core::LoopCounters counters() const noexcept;

  // Liveness of the writer (stat() of the path: not for a tight loop, call it when read_next() is empty).
  [[nodiscard]] WriterLiveness check() const;
  [[nodiscard]] std::uint64_t heartbeat_age_ns() const noexcept;
  // The header's writer pid exists, is not a zombie and has the recorded start time (reads /proc: not RT).
  [[nodiscard]] bool writer_alive() const;
  // True once the file was truncated under the mapping: the access that hit the missing pages raised SIGBUS
  // and the process-wide guard (mapping_guard.hpp) mapped zero pages over it instead of letting the process
  // die.
  [[nodiscard]] bool truncated() const noexcept;

  void seek_to_newest() noexcept;  // cursor = head (skip everything published so far, not counted as lost)
  void seek_to_oldest() noexcept;  // cursor = oldest sample still in the ring

  [[nodiscard]] std::uint64_t cursor() const noexcept { return cursor_; }
  [[nodiscard]] std::uint64_t head() const noexcept;
  [[nodiscard]] std::uint64_t accepted() const noexcept { return accepted_; }
  [[nodiscard]] std::uint64_t lost() const noexcept { return lost_; }
  [[nodiscard]] std::uint64_t torn() const noexcept { return torn_; }
  [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }
  [[nodiscard]] std::uint64_t writer_pid() const noexcept;
  [[nodiscard]] std::uint64_t period_ns() const noexcept;
  [[nodiscard]] std::uint64_t version_minor() const noexcept;
  [[nodiscard]] std::size_t slot_count() const noexcept { return slot_count_; }
  [[nodiscard]] const std::string& path() const noexcept { return mapping_.path(); }
  [[nodiscard]] const RingHeader& header() const noexcept { return *header_; }

  void set_copy_hook_for_test(CopyHook hook, void* context) noexcept {
    hook_ = hook;
    hook_context_ = context;
  }

 private:
  StateRingReader() = default;
  // One try of attach(); `retry` when the file is missing or not ready yet (a starting writer).
  static Result<StateRingReader> attach_once(const std::string& path, const RingReaderOptions& options,
                                             bool& retry);
  [[nodiscard]] const RingSlot& slot(std::uint64_t index) const noexcept;

  detail::RingMapping mapping_;
  const RingHeader* header_ = nullptr;
  const unsigned char* slots_ = nullptr;
  std::size_t slot_count_ = 0;
  std::size_t slot_size_ = 0;
  std::uint64_t mask_ = 0;
  std::uint64_t cursor_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t torn_ = 0;
  std::uint64_t generation_ = 0;
  std::chrono::nanoseconds max_heartbeat_age_{0};
  CopyHook hook_ = nullptr;
  void* hook_context_ = nullptr;
};

}  // namespace bikesim::ipc
