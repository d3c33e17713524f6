#pragma once
// Survives the truncation of a mapped ring file (docs/design.md §13). A MAP_SHARED mapping of a file that
// someone truncates raises SIGBUS on the next access beyond the new end. A process-wide SIGBUS handler looks
// the faulting address up in a fixed table of guarded mappings; if it is one of them, it maps private
// anonymous memory over the whole mapping (same address, same protection) and marks the entry lost, and the
// faulting access is retried there. Any other SIGBUS goes to the handler that was installed before (by
// default: the process dies as before). The table is lock-free and fixed-size: guard()/unguard() are not RT,
// the handler and lost() are.
#include <atomic>
#include <cstddef>

namespace bikesim::ipc::detail {

class MappingGuard {
 public:
  static constexpr int kMaxMappings = 16;

  // Guards [address, address + size); `writable` gives the replacement PROT_READ|PROT_WRITE, else PROT_READ.
  // Returns the entry's index, or -1 when the table is full (the mapping then stays unguarded, as before).
  static int guard(void* address, std::size_t size, bool writable) noexcept;
  static void unguard(int index) noexcept;
  // True once the mapping of entry `index` was replaced (its file was truncated under it).
  [[nodiscard]] static bool lost(int index) noexcept;
  // Clears the mark after the owner mapped a new file over the same range.
  static void clear_lost(int index) noexcept;
};

}  // namespace bikesim::ipc::detail
