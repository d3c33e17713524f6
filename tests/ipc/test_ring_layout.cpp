// State ring ABI v1: the layout every reader (bikesimctl, Python) depends on.
#include <doctest/doctest.h>

#include <cstring>

#include "bikesim/ipc/ring_layout.hpp"

using namespace bikesim;
using namespace bikesim::ipc;

TEST_CASE("ring ABI v1: sizes and offsets") {
  // The static_asserts in ring_layout.hpp already fail the build; these repeat the numbers a Python reader
  // uses.
  CHECK(kRingHeaderSize == 12288);
  CHECK(kSlotSize == 256);
  CHECK(sizeof(RingSlot) == 256);
  CHECK(alignof(RingSlot) == 64);
  CHECK(core::kCycleRecordWords == 27);
  CHECK(core::kCycleRecordWords <= kSlotPayloadCapacityWords);
  CHECK(offsetof(RingHeader, head) == 128);
  CHECK(offsetof(RingHeader, heartbeat_ns) == 192);
  CHECK(offsetof(RingHeader, counters) == 256);
  CHECK(ring_file_size(16384) == 12288 + 16384 * 256);
  CHECK(std::atomic<std::uint64_t>::is_always_lock_free);
}

TEST_CASE("ring magic spells BKSIMRNG in file byte order") {
  char bytes[8];
  std::memcpy(bytes, &kRingMagic, 8);
  CHECK(std::string(bytes, 8) == "BKSIMRNG");
}

TEST_CASE("schema hash covers field types, names and columns") {
  CHECK(kSchemaHash == cycle_record_schema_hash());
  // Recompute by hand for a one-field change: renaming, retyping or reordering must change the hash.
  std::uint64_t renamed = fnv1a64("bikesim.CycleRecord;");
  std::uint64_t original = renamed;
  bool first = true;
#define HASH_FIELD(type, name, column)                                                        \
  original = fnv1a64(#type " " #name " " column ";", original);                               \
  renamed = fnv1a64(first ? "double t_sec t_sec;" : #type " " #name " " column ";", renamed); \
  first = false;
  BIKESIM_CYCLE_RECORD_FIELDS(HASH_FIELD)
#undef HASH_FIELD
  CHECK(original == kSchemaHash);
  CHECK(renamed != kSchemaHash);
  CHECK(fnv1a64("a") != fnv1a64("b"));
}
