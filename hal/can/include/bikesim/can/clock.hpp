#pragma once
// Time source for the CANopen layer: the RT path only reads it; the blocking boot helpers also sleep through
// it. Tests substitute a clock whose sleep advances virtual time and runs an in-process emulator.
#include <cstdint>

namespace bikesim::can {

class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual std::uint64_t now_ns() = 0;
  // Blocking helpers call this while they wait (never on the RT path).
  virtual void sleep_for_ns(std::uint64_t ns) = 0;
};

// CLOCK_MONOTONIC and nanosleep.
class MonotonicClock final : public Clock {
 public:
  std::uint64_t now_ns() override;
  void sleep_for_ns(std::uint64_t ns) override;
};

}  // namespace bikesim::can
