#pragma once
// Rate-limited logging for messages that a client can cause at will (refusals, evictions, idle closes): at
// most `burst` lines per `window` for one reason, then a single "suppressed K similar messages" line when the
// window ends (or at flush_all(), e.g. when the server stops). A flood of connections thus costs a bounded
// number of log lines.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

namespace bikesim::ipc::detail {

// The counting part, without any logging (unit-tested alone).
class LogThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  LogThrottle(std::size_t burst, Clock::duration window) : burst_(burst), window_(window) {}

  // true: log this message now; false: it was counted as suppressed.
  [[nodiscard]] bool admit(Clock::time_point now);
  // Suppressed messages of a window that has ended by `now` (or of the current one when `force`); resets
  // them.
  [[nodiscard]] std::uint64_t take_suppressed(Clock::time_point now, bool force);
  // When the current window ends, if it has suppressed messages to report.
  [[nodiscard]] std::optional<Clock::time_point> report_due() const;
  [[nodiscard]] std::uint64_t suppressed_total() const noexcept { return suppressed_total_; }
  [[nodiscard]] Clock::duration window() const noexcept { return window_; }
  [[nodiscard]] std::size_t burst() const noexcept { return burst_; }

 private:
  std::size_t burst_;
  Clock::duration window_;
  bool open_ = false;  // a window has started
  Clock::time_point window_start_{};
  std::size_t logged_in_window_ = 0;
  std::uint64_t suppressed_ = 0;  // in the current window, not reported yet
  std::uint64_t suppressed_total_ = 0;
};

// A LogThrottle with a spdlog level and the reason it reports in its summary line.
class RateLimitedLog {
 public:
  using Clock = LogThrottle::Clock;
  RateLimitedLog(std::string reason, spdlog::level::level_enum level, std::size_t burst = 5,
                 Clock::duration window = std::chrono::seconds(10))
      : reason_(std::move(reason)), level_(level), throttle_(burst, window) {}

  // `make_message()` is called only when the line is really logged (no formatting for suppressed ones).
  template <typename MakeMessage>
  void log(Clock::time_point now, MakeMessage&& make_message) {
    report(now, false);
    if (throttle_.admit(now)) spdlog::log(level_, "{}", make_message());
  }
  // Logs the summary line of an ended window (every window when `force`).
  void report(Clock::time_point now, bool force);
  [[nodiscard]] std::optional<Clock::time_point> report_due() const { return throttle_.report_due(); }
  [[nodiscard]] std::uint64_t suppressed_total() const noexcept { return throttle_.suppressed_total(); }

 private:
  std::string reason_;
  spdlog::level::level_enum level_;
  LogThrottle throttle_;
};

}  // namespace bikesim::ipc::detail
