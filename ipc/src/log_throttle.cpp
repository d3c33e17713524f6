#include "log_throttle.hpp"

namespace bikesim::ipc::detail {

bool LogThrottle::admit(Clock::time_point now) {
  if (!open_ || now - window_start_ >= window_) {
    // A new window. Its suppressed count must have been taken by take_suppressed() first (RateLimitedLog::log
    // does); otherwise it carries over into this window's summary rather than being lost.
    open_ = true;
    window_start_ = now;
    logged_in_window_ = 0;
  }
  if (logged_in_window_ < burst_) {
    ++logged_in_window_;
    return true;
  }
  ++suppressed_;
  ++suppressed_total_;
  return false;
}

std::uint64_t LogThrottle::take_suppressed(Clock::time_point now, bool force) {
  if (suppressed_ == 0) return 0;
  if (!force && now - window_start_ < window_) return 0;
  return std::exchange(suppressed_, 0);
}

std::optional<LogThrottle::Clock::time_point> LogThrottle::report_due() const {
  if (suppressed_ == 0) return std::nullopt;
  return window_start_ + window_;
}

void RateLimitedLog::report(Clock::time_point now, bool force) {
  const std::uint64_t n = throttle_.take_suppressed(now, force);
  if (n == 0) return;
  const auto window_s = std::chrono::duration_cast<std::chrono::seconds>(throttle_.window()).count();
  spdlog::log(level_, "control: suppressed {} similar messages ({}; at most {} are logged per {} s)", n,
              reason_, throttle_.burst(), window_s);
}

}  // namespace bikesim::ipc::detail
