#include "bikesim/can/clock.hpp"

#include <ctime>

namespace bikesim::can {

std::uint64_t MonotonicClock::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

void MonotonicClock::sleep_for_ns(std::uint64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000ull);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000ull);
  while (nanosleep(&ts, &ts) != 0) {
  }
}

}  // namespace bikesim::can
