#pragma once
// In-process CAN medium for tests and the in-process emulator: every frame sent through one endpoint is
// delivered to all other endpoints (like a real bus without own-message echo). Fixed capacity,
// allocation-free after construction, single-threaded (no locks): use it from one thread.
#include <array>
#include <cstddef>
#include <cstdint>

#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/can_frame.hpp"

namespace bikesim::can {

class LoopbackMedium;

class LoopbackEndpoint final : public CanBus {
 public:
  static constexpr std::size_t kCapacity = 1024;
  SendResult send(const CanFrame& frame) override;
  bool receive(CanFrame& out) override;
  [[nodiscard]] const BusErrorCounters& errors() const override { return errors_; }
  BusErrorCounters& mutable_errors() { return errors_; }
  [[nodiscard]] std::size_t pending() const { return count_; }
  // Test hook: refuse sends (queue full) while set.
  void set_tx_blocked(bool b) { tx_blocked_ = b; }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }

 private:
  friend class LoopbackMedium;
  bool push(const CanFrame& f);
  LoopbackMedium* medium_ = nullptr;
  std::array<CanFrame, kCapacity> queue_{};
  std::size_t head_ = 0, count_ = 0;
  BusErrorCounters errors_{};
  bool tx_blocked_ = false;
  std::uint64_t sent_ = 0;
};

class LoopbackMedium {
 public:
  static constexpr std::size_t kMaxEndpoints = 4;
  explicit LoopbackMedium(std::size_t endpoints = 2);
  LoopbackMedium(const LoopbackMedium&) = delete;
  LoopbackMedium& operator=(const LoopbackMedium&) = delete;
  LoopbackEndpoint& endpoint(std::size_t i) { return eps_[i]; }
  // Optional observer of every frame on the medium (a candump of the test).
  void set_tap(void (*tap)(void* ctx, const CanFrame& f), void* ctx) {
    tap_ = tap;
    tap_ctx_ = ctx;
  }
  // Virtual time stamped into delivered frames.
  void set_time_ns(std::uint64_t t) { now_ns_ = t; }

 private:
  friend class LoopbackEndpoint;
  void deliver(const LoopbackEndpoint* from, const CanFrame& f);
  std::array<LoopbackEndpoint, kMaxEndpoints> eps_{};
  std::size_t n_;
  void (*tap_)(void*, const CanFrame&) = nullptr;
  void* tap_ctx_ = nullptr;
  std::uint64_t now_ns_ = 0;
};

}  // namespace bikesim::can
