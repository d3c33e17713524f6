#include "mapping_guard.hpp"

#include <signal.h>
#include <sys/mman.h>

#include <array>
#include <cstdint>
#include <mutex>

namespace bikesim::ipc::detail {

namespace {

struct Entry {
  std::atomic<std::uintptr_t> begin{0};  // 0: free
  std::atomic<std::uintptr_t> end{0};
  std::atomic<bool> writable{false};
  std::atomic<bool> lost{false};
};

std::array<Entry, MappingGuard::kMaxMappings> g_entries;
struct sigaction g_previous {};
std::once_flag g_installed;

void chain_to_previous(int signo, siginfo_t* info, void* context) {
  if ((g_previous.sa_flags & SA_SIGINFO) != 0 && g_previous.sa_sigaction != nullptr) {
    g_previous.sa_sigaction(signo, info, context);
    return;
  }
  if (g_previous.sa_handler != SIG_IGN && g_previous.sa_handler != SIG_DFL &&
      g_previous.sa_handler != nullptr) {
    g_previous.sa_handler(signo);
    return;
  }
  // Default action: restore it and return; the access faults again and the process dies of SIGBUS as before.
  signal(SIGBUS, SIG_DFL);
}

void on_sigbus(int signo, siginfo_t* info, void* context) {
  const auto address = reinterpret_cast<std::uintptr_t>(info->si_addr);
  for (Entry& e : g_entries) {
    const std::uintptr_t begin = e.begin.load(std::memory_order_acquire);
    if (begin == 0 || address < begin || address >= e.end.load(std::memory_order_acquire)) continue;
    // mmap is a plain system call on Linux (async-signal-safe in practice; POSIX does not list it). MAP_FIXED
    // replaces the pages of the truncated file atomically with zero pages: readers see an empty ring, the
    // writer's stores land in private memory until its owner maps a new file there.
    const int prot = e.writable.load(std::memory_order_relaxed) ? PROT_READ | PROT_WRITE : PROT_READ;
    void* p = mmap(reinterpret_cast<void*>(begin), e.end.load(std::memory_order_relaxed) - begin, prot,
                   MAP_FIXED | MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) break;
    e.lost.store(true, std::memory_order_release);
    return;
  }
  chain_to_previous(signo, info, context);
}

void install() {
  struct sigaction sa {};
  sa.sa_sigaction = on_sigbus;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGBUS, &sa, &g_previous);
}

}  // namespace

int MappingGuard::guard(void* address, std::size_t size, bool writable) noexcept {
  std::call_once(g_installed, install);
  const auto begin = reinterpret_cast<std::uintptr_t>(address);
  for (int i = 0; i < kMaxMappings; ++i) {
    Entry& e = g_entries[static_cast<std::size_t>(i)];
    std::uintptr_t expected = 0;
    // Claim the slot with a placeholder (never a valid address range: end stays 0 until set), then publish.
    if (!e.begin.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) continue;
    e.writable.store(writable, std::memory_order_relaxed);
    e.lost.store(false, std::memory_order_relaxed);
    e.end.store(begin + size, std::memory_order_release);
    e.begin.store(begin, std::memory_order_release);
    return i;
  }
  return -1;
}

void MappingGuard::unguard(int index) noexcept {
  if (index < 0 || index >= kMaxMappings) return;
  Entry& e = g_entries[static_cast<std::size_t>(index)];
  e.end.store(0, std::memory_order_release);
  e.begin.store(0, std::memory_order_release);
}

bool MappingGuard::lost(int index) noexcept {
  if (index < 0 || index >= kMaxMappings) return false;
  return g_entries[static_cast<std::size_t>(index)].lost.load(std::memory_order_acquire);
}

void MappingGuard::clear_lost(int index) noexcept {
  if (index < 0 || index >= kMaxMappings) return;
  g_entries[static_cast<std::size_t>(index)].lost.store(false, std::memory_order_release);
}

}  // namespace bikesim::ipc::detail
