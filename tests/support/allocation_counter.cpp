#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define BIKESIM_SANITIZED 1
// Declared here: GCC ships no sanitizer/allocator_interface.h, but libasan exports the function.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

namespace {
thread_local bool t_armed = false;
thread_local std::uint64_t t_count = 0;

inline void note_allocation() {
  if (t_armed) ++t_count;
}
}  // namespace

namespace bikesim::test {

AllocationCounter::AllocationCounter() : start_(t_count) { t_armed = true; }
AllocationCounter::~AllocationCounter() { t_armed = false; }
std::uint64_t AllocationCounter::allocations() const { return t_count - start_; }

}  // namespace bikesim::test

#if defined(BIKESIM_SANITIZED)
// The sanitizer owns malloc and reports each allocation to this hook; operator new below ends in malloc.
namespace {
void malloc_hook(const volatile void*, std::size_t) { note_allocation(); }
void free_hook(const volatile void*) {}
struct InstallHooks {
  InstallHooks() { __sanitizer_install_malloc_and_free_hooks(malloc_hook, free_hook); }
} g_install_hooks;
inline void* raw_malloc(std::size_t n) { return std::malloc(n); }
inline void* raw_aligned(std::size_t a, std::size_t n) { return std::aligned_alloc(a, n); }
inline void note_new() {}
}  // namespace
#else
// glibc: interpose the malloc family and forward to the real allocator.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  note_allocation();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  note_allocation();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  note_allocation();
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;  // ENOMEM
}
}
namespace {
inline void* raw_malloc(std::size_t n) { return __libc_malloc(n); }
inline void* raw_aligned(std::size_t a, std::size_t n) { return __libc_memalign(a, n); }
inline void note_new() { note_allocation(); }
}  // namespace
#endif

namespace bikesim::test {
bool counts_malloc() { return true; }
}  // namespace bikesim::test

// Replaceable global operator new/delete, counted once per call.
void* operator new(std::size_t n) {
  note_new();
  if (void* p = raw_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_new();
  return raw_malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a) {
  note_new();
  const auto align = static_cast<std::size_t>(a);
  if (void* p = raw_aligned(align, (n + align - 1) & ~(align - 1))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
