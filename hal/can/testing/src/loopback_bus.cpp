#include "bikesim/can/testing/loopback_bus.hpp"

namespace bikesim::can {

LoopbackMedium::LoopbackMedium(std::size_t endpoints)
    : n_(endpoints > kMaxEndpoints ? kMaxEndpoints : endpoints) {
  for (auto& e : eps_) e.medium_ = this;
}

void LoopbackMedium::deliver(const LoopbackEndpoint* from, const CanFrame& f) {
  if (tap_) tap_(tap_ctx_, f);
  for (std::size_t i = 0; i < n_; ++i) {
    if (&eps_[i] == from) continue;
    CanFrame copy = f;
    copy.timestamp_ns = now_ns_;
    if (!eps_[i].push(copy)) ++eps_[i].errors_.rx_overflow;
  }
}

SendResult LoopbackEndpoint::send(const CanFrame& frame) {
  if (tx_blocked_) {
    ++errors_.tx_queue_full;
    return SendResult::kQueueFull;
  }
  if (frame.dlc > 8) return SendResult::kError;
  ++sent_;
  medium_->deliver(this, frame);
  return SendResult::kSent;
}

bool LoopbackEndpoint::push(const CanFrame& f) {
  if (count_ == kCapacity) return false;
  queue_[(head_ + count_) % kCapacity] = f;
  ++count_;
  return true;
}

bool LoopbackEndpoint::receive(CanFrame& out) {
  if (count_ == 0) return false;
  out = queue_[head_];
  head_ = (head_ + 1) % kCapacity;
  --count_;
  return true;
}

}  // namespace bikesim::can
