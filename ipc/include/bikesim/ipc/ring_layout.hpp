#pragma once
// State ring ABI v1 (docs/design.md §7): the byte layout of the shared-memory file, shared by the writer
// (bikesimd's RT loop) and every reader (bikesimctl, the DDS publisher, Python via numpy.memmap).
// Little-endian, every field one 8-byte word accessed as std::atomic<uint64_t> (lock-free, so a PROT_READ
// mapping can be read with plain loads).
//
//   offset 0            RingHeader (identity, head, heartbeat, loop counters), padded to kRingHeaderSize (a
//   page multiple) offset header_size  slot_count slots of slot_size bytes: [seq, payload word 0 ..
//   payload_words-1, unused...]
//
// Sample k (k = 0, 1, ...) lives in slot k % slot_count. Writer: seq = 2k+1, release fence, payload words
// (relaxed), seq = 2k+2 (release), head = k+1 (release). Reader: head (acquire); seq s1 == 2k+2; copy;
// acquire fence; seq s2 == s1. Anchors: Linux seqcount latch; Boehm, "Can seqlocks get along with programming
// language memory models?" (MSPC 2012); Aeron/Agrona broadcast buffer (per-reader cursor, lapping detected by
// the reader).
//
// Compatibility: a reader accepts the same major version and any minor version; the schema hash (of the
// CycleRecord field list) must match exactly. Minor versions may only use reserved words / append after the
// counters.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/loop_counters.hpp"

namespace bikesim::ipc {

[[nodiscard]] constexpr std::uint64_t fourcc8(std::string_view s) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8 && i < s.size(); ++i)
    v |= std::uint64_t(static_cast<unsigned char>(s[i])) << (8 * i);
  return v;
}

inline constexpr std::uint64_t kRingMagic = fourcc8("BKSIMRNG");  // bytes "BKSIMRNG" at offset 0
inline constexpr std::uint64_t kRingVersionMajor = 1;
inline constexpr std::uint64_t kRingVersionMinor = 0;
inline constexpr std::size_t kRingPageSize = 4096;
inline constexpr std::size_t kSlotSize = 256;
inline constexpr std::size_t kSlotPayloadCapacityWords = kSlotSize / 8 - 1;  // words after seq
inline constexpr std::size_t kLoopCounterWords = sizeof(core::LoopCounters) / sizeof(std::uint64_t);

// FNV-1a 64 over "type name column;" of every CycleRecord field, in order (types as spelled in the X-macro).
[[nodiscard]] constexpr std::uint64_t fnv1a64(std::string_view s, std::uint64_t h = 0xcbf29ce484222325ull) {
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

[[nodiscard]] constexpr std::uint64_t cycle_record_schema_hash() {
  std::uint64_t h = fnv1a64("bikesim.CycleRecord;");
#define BIKESIM_HASH_FIELD(type, name, column) h = fnv1a64(#type " " #name " " column ";", h);
  BIKESIM_CYCLE_RECORD_FIELDS(BIKESIM_HASH_FIELD)
#undef BIKESIM_HASH_FIELD
  return h;
}

inline constexpr std::uint64_t kSchemaHash = cycle_record_schema_hash();

// NOLINTNEXTLINE(clang-analyzer-optin.performance.Padding): the cache-line padding is the layout (version 1)
struct RingHeader {
  // Identity: written once at creation; version then magic are written LAST (release), readers check magic
  // first.
  std::atomic<std::uint64_t> magic;          // kRingMagic
  std::atomic<std::uint64_t> version_major;  // kRingVersionMajor
  std::atomic<std::uint64_t> version_minor;  // kRingVersionMinor
  std::atomic<std::uint64_t> header_size;    // bytes before slot 0, multiple of kRingPageSize
  std::atomic<std::uint64_t> slot_size;      // bytes per slot (kSlotSize in v1)
  std::atomic<std::uint64_t> slot_count;     // power of two
  std::atomic<std::uint64_t> payload_words;  // kCycleRecordWords
  std::atomic<std::uint64_t> schema_hash;    // kSchemaHash
  std::atomic<std::uint64_t> writer_pid;     // the daemon's pid
  std::atomic<std::uint64_t>
      writer_start_ticks;                 // /proc/<pid>/stat starttime (guards against pid reuse), 0 unknown
  std::atomic<std::uint64_t> generation;  // strictly increasing across daemon starts on the same path
  std::atomic<std::uint64_t> created_realtime_ns;  // CLOCK_REALTIME at creation
  std::atomic<std::uint64_t> period_ns;            // loop period (1 000 000 at 1 kHz), 0 unknown
  std::atomic<std::uint64_t> reserved_identity[3];
  // Published-sample count: readers poll it, so it has a cache line of its own.
  alignas(64) std::atomic<std::uint64_t> head;
  // Liveness and loop counters, updated every cycle with relaxed stores.
  alignas(64) std::atomic<std::uint64_t> heartbeat_ns;  // CLOCK_MONOTONIC of the last heartbeat()
  std::atomic<std::uint64_t> heartbeat_realtime_ns;     // CLOCK_REALTIME of the same
  std::atomic<std::uint64_t> writer_closed;             // 1 once the writer closed cleanly
  std::atomic<std::uint64_t> reserved_live[5];
  alignas(64) std::atomic<std::uint64_t> counters[kLoopCounterWords];  // core::LoopCounters, word for word
};

[[nodiscard]] constexpr std::size_t round_up(std::size_t v, std::size_t m) { return (v + m - 1) / m * m; }
inline constexpr std::size_t kRingHeaderSize = round_up(sizeof(RingHeader), kRingPageSize);

struct alignas(64) RingSlot {
  std::atomic<std::uint64_t> seq;
  std::atomic<std::uint64_t> words[kSlotPayloadCapacityWords];
};

[[nodiscard]] constexpr std::size_t ring_file_size(std::size_t slot_count) {
  return kRingHeaderSize + slot_count * kSlotSize;
}

// --- ABI checks: any change here is a major version bump.
static_assert(std::atomic<std::uint64_t>::is_always_lock_free,
              "ring words must be lock-free (PROT_READ readers)");
static_assert(sizeof(std::atomic<std::uint64_t>) == 8 && alignof(std::atomic<std::uint64_t>) == 8);
static_assert(sizeof(RingSlot) == kSlotSize);
static_assert(core::kCycleRecordWords <= kSlotPayloadCapacityWords, "CycleRecord outgrew the slot");
static_assert(sizeof(core::LoopCounters) % 8 == 0);
static_assert(offsetof(RingHeader, magic) == 0);
static_assert(offsetof(RingHeader, version_major) == 8);
static_assert(offsetof(RingHeader, version_minor) == 16);
static_assert(offsetof(RingHeader, header_size) == 24);
static_assert(offsetof(RingHeader, slot_size) == 32);
static_assert(offsetof(RingHeader, slot_count) == 40);
static_assert(offsetof(RingHeader, payload_words) == 48);
static_assert(offsetof(RingHeader, schema_hash) == 56);
static_assert(offsetof(RingHeader, writer_pid) == 64);
static_assert(offsetof(RingHeader, writer_start_ticks) == 72);
static_assert(offsetof(RingHeader, generation) == 80);
static_assert(offsetof(RingHeader, created_realtime_ns) == 88);
static_assert(offsetof(RingHeader, period_ns) == 96);
static_assert(offsetof(RingHeader, head) == 128);
static_assert(offsetof(RingHeader, heartbeat_ns) == 192);
static_assert(offsetof(RingHeader, heartbeat_realtime_ns) == 200);
static_assert(offsetof(RingHeader, writer_closed) == 208);
static_assert(offsetof(RingHeader, counters) == 256);
static_assert(kRingHeaderSize % kRingPageSize == 0 && kRingHeaderSize >= sizeof(RingHeader));
static_assert(kRingHeaderSize == 12288, "header size is part of ABI v1");

}  // namespace bikesim::ipc
