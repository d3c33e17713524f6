#pragma once
// The RT loop's schedule of commands with an `at_cycle` (docs/design.md §14): a fixed-size array kept sorted
// by (at_cycle, arrival), so the loop applies each one before the sample of exactly its cycle, in the order
// they arrived within a cycle. No allocation: insert shifts at most kScheduleCapacity elements (a trial keeps
// a few dozen waiting), pop takes from the front.
#include <array>
#include <cstddef>
#include <cstdint>

#include "bikesim/ipc/command_outcome.hpp"
#include "bikesim/ipc/control_command.hpp"

namespace bikesim::loop {

class CommandSchedule {
 public:
  [[nodiscard]] bool full() const noexcept { return size_ == ipc::kScheduleCapacity; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }

  // False when full. Commands with the same at_cycle keep their arrival order.
  bool insert(const ipc::ControlCommand& command) noexcept {
    if (full()) return false;
    std::size_t i = size_;
    while (i > 0 && items_[i - 1].at_cycle > command.at_cycle) {
      items_[i] = items_[i - 1];
      --i;
    }
    items_[i] = command;
    ++size_;
    return true;
  }

  // Takes the command with `seq` out (false: it is not waiting here).
  bool remove(std::uint64_t seq) noexcept {
    for (std::size_t i = 0; i < size_; ++i) {
      if (items_[i].seq != seq) continue;
      for (std::size_t j = i + 1; j < size_; ++j) items_[j - 1] = items_[j];
      --size_;
      return true;
    }
    return false;
  }

  // The next command due at or before `cycle` (false: none). The loop calls it every cycle, so nothing is
  // ever due before the current cycle once the loop runs; the "or before" only covers the cycle of insertion.
  bool pop_due(std::uint64_t cycle, ipc::ControlCommand& out) noexcept {
    if (size_ == 0 || items_[0].at_cycle > cycle) return false;
    out = items_[0];
    for (std::size_t i = 1; i < size_; ++i) items_[i - 1] = items_[i];
    --size_;
    return true;
  }

 private:
  std::array<ipc::ControlCommand, ipc::kScheduleCapacity> items_{};
  std::size_t size_ = 0;
};

}  // namespace bikesim::loop
