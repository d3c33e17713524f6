#pragma once
// Counts heap allocations (operator new and malloc/calloc/realloc/aligned_alloc) made by the current thread
// while a scope is armed. Link the `bikesim_allocation_counter` library into a test to use it. In sanitizer
// builds malloc is counted through the sanitizer's allocation hooks, elsewhere by interposing glibc's malloc.
#include <cstdint>

namespace bikesim::test {

class AllocationCounter {
 public:
  AllocationCounter();   // arms counting for this thread
  ~AllocationCounter();  // disarms
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  [[nodiscard]] std::uint64_t allocations() const;

 private:
  std::uint64_t start_;
};

// True when the malloc family is counted too (not only operator new): always, by interposition or sanitizer
// hooks.
bool counts_malloc();

}  // namespace bikesim::test
