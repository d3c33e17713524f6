#pragma once
// Bounded single-producer single-consumer queue (Lamport, with cached indices as in Rigtorp's SPSCQueue /
// folly ProducerConsumerQueue). Wait-free: each operation is a bounded number of loads and stores; no
// allocation after construction (storage is inline), no locks, no syscalls. Exactly one producer thread and
// one consumer thread. Used to pass control commands from the socket thread to the RT loop (docs/design.md
// §8).
#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <type_traits>

namespace bikesim::ipc {

template <class T, std::size_t N>
class SpscQueue {
  static_assert(N >= 2 && std::has_single_bit(N), "capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "elements are copied by value on the RT path");

 public:
  static constexpr std::size_t kCapacity = N;

  // Producer side. False if the queue is full (the element is not enqueued).
  bool try_push(const T& value) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ == N) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ == N) return false;
    }
    slots_[tail & (N - 1)] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. False if the queue is empty (`out` untouched).
  bool try_pop(T& out) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = slots_[head & (N - 1)];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Approximate (exact when called from either side while the other is idle).
  [[nodiscard]] std::size_t size() const noexcept {
    return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_acquire);
  }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }

 private:
  // Producer-owned and consumer-owned indices on separate cache lines (no false sharing).
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::size_t head_cache_ = 0;  // producer's copy of head_
  alignas(64) std::atomic<std::size_t> head_{0};
  std::size_t tail_cache_ = 0;  // consumer's copy of tail_
  alignas(64) std::array<T, N> slots_{};
};

}  // namespace bikesim::ipc
