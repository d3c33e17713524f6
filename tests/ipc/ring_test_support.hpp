#pragma once
// Helpers shared by the ipc tests and the ring_test_peer program: unique shm names, self-checking records,
// child processes.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bikesim/core/cycle_record.hpp"
#include "child_process.hpp"

namespace bikesim::ipc::test {

using Words = std::array<std::uint64_t, core::kCycleRecordWords>;
inline constexpr std::size_t kCycleWord = offsetof(core::CycleRecord, cycle) / 8;
inline constexpr std::size_t kStampWord = offsetof(core::CycleRecord, stamp_ns) / 8;

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Checksum over every word except stamp_ns (which carries it).
inline std::uint64_t record_checksum(const Words& w) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (i == kStampWord) continue;
    h = splitmix64(h ^ w[i]);
  }
  return h;
}

// Sample k: cycle = k, other words pseudo-random from k, stamp_ns = checksum.
inline core::CycleRecord make_checked_record(std::uint64_t k) {
  Words w{};
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = splitmix64(k * 64 + i);
  w[kCycleWord] = k;
  w[kStampWord] = record_checksum(w);
  return std::bit_cast<core::CycleRecord>(w);
}

inline bool record_is_intact(const core::CycleRecord& r) {
  const auto w = std::bit_cast<Words>(r);
  return w[kStampWord] == record_checksum(w);
}

inline std::string unique_shm_path(const std::string& tag) {
  static std::atomic<int> counter{0};
  return "/dev/shm/bikesim-test-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

inline std::string unique_socket_path(const std::string& tag) {
  static std::atomic<int> counter{0};
  return "/tmp/bikesim-test-" + tag + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++) +
         ".sock";
}

// A child process with its stdout and stderr on a pipe (tests/support/child_process.hpp).
using Child = bikesim::test::ChildProcess;
inline std::unique_ptr<Child> spawn(const std::vector<std::string>& argv,
                                    const std::vector<std::string>& extra_env = {}) {
  return std::make_unique<Child>(bikesim::test::PipeOutput{}, argv, extra_env);
}

}  // namespace bikesim::ipc::test
