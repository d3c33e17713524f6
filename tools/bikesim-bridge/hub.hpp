#pragma once
// The hand-over from the source threads (ring or DDS) to the server thread. A source never waits for the
// server: push() takes a short mutex and, when the inbox is full (the server thread is stalled), drops the
// oldest sample and counts it. The server thread drains everything at once.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>

#include "channels.hpp"

namespace bikesim::bridge {

struct Sample {
  ChannelId channel = ChannelId::kPose;
  std::uint64_t stamp_ns = 0;  // the sample's own timestamp (CLOCK_REALTIME of the source cycle)
  std::string payload;         // JSON
};

class Hub {
 public:
  explicit Hub(std::size_t capacity = 4096) : capacity_(capacity) {}

  // Called after a push that made the inbox non-empty (wakes the server thread; must not block).
  void set_wake(std::function<void()> wake) { wake_ = std::move(wake); }

  void push(Sample sample);
  // Moves every waiting sample into `out` (appended).
  void drain(std::deque<Sample>& out);

  [[nodiscard]] std::uint64_t pushed() const { return pushed_.load(); }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(); }
  [[nodiscard]] std::uint64_t newest_stamp_ns() const { return newest_stamp_ns_.load(); }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::deque<Sample> inbox_;
  std::function<void()> wake_;
  std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> newest_stamp_ns_{0};
};

}  // namespace bikesim::bridge
