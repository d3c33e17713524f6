#include "hub.hpp"

namespace bikesim::bridge {

void Hub::push(Sample sample) {
  if (sample.stamp_ns > newest_stamp_ns_.load(std::memory_order_relaxed)) {
    newest_stamp_ns_.store(sample.stamp_ns, std::memory_order_relaxed);
  }
  bool was_empty = false;
  {
    std::lock_guard lock(mutex_);
    if (inbox_.size() >= capacity_) {
      inbox_.pop_front();
      dropped_.fetch_add(1, std::memory_order_relaxed);
    }
    was_empty = inbox_.empty();
    inbox_.push_back(std::move(sample));
  }
  pushed_.fetch_add(1, std::memory_order_relaxed);
  if (was_empty && wake_) wake_();
}

void Hub::drain(std::deque<Sample>& out) {
  std::lock_guard lock(mutex_);
  for (auto& s : inbox_) out.push_back(std::move(s));
  inbox_.clear();
}

}  // namespace bikesim::bridge
