#pragma once
// The control server's connection bookkeeping (docs/design.md §8): the policy (limits, probation, idle
// deadlines), the spare descriptor, the accept back-off, the rate-limited logs and the counters that status
// reports under "control". Everything here runs on the server thread except the counters, which tests read
// from outside.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "bikesim/ipc/control_server.hpp"
#include "connection_policy.hpp"
#include "fd_reserve.hpp"
#include "log_throttle.hpp"

namespace bikesim::ipc {
// The counters of status's "control" object, under their member names.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ControlCounters, poll_wakeups, refused_no_fds, accept_stalls, idle_closed,
                                   probation_admitted, evicted, probation_rejected)
}  // namespace bikesim::ipc

namespace bikesim::ipc::detail {

// After an accept that nobody could be told about (ENFILE, or the spare was taken), the listening socket is
// left out of poll() this long: it stays readable, so polling it would spin.
inline constexpr std::chrono::milliseconds kAcceptBackoff{100};

struct AtomicCounters {
  std::atomic<std::uint64_t> poll_wakeups{0}, refused_no_fds{0}, accept_stalls{0}, idle_closed{0},
      probation_admitted{0}, evicted{0}, probation_rejected{0};
};

struct ConnectionState {
  explicit ConnectionState(const ControlServerOptions& options);

  ConnectionPolicy policy;
  SpareFd spare;
  Clock::time_point accept_paused_until{};
  AtomicCounters counters;
  RateLimitedLog log_probation{"connections on probation", spdlog::level::warn};
  RateLimitedLog log_evicted{"probation connections closed for newer ones", spdlog::level::warn};
  RateLimitedLog log_idle{"idle connections closed", spdlog::level::info};
  RateLimitedLog log_no_fds{"clients refused: out of file descriptors", spdlog::level::warn};
  RateLimitedLog log_stalled{"accept failures", spdlog::level::err};

  [[nodiscard]] bool accepting(Clock::time_point now) const { return now >= accept_paused_until; }
  // poll()'s timeout: until the earliest of `deadline` (the next idle deadline, if any), the end of the
  // accept back-off and the next due log summary; -1 when nothing is due.
  [[nodiscard]] int poll_timeout_ms(std::optional<Clock::time_point> deadline, Clock::time_point now) const;
  void report_logs(Clock::time_point now, bool force);
  [[nodiscard]] ControlCounters snapshot() const;
  // The "control" object of the status answer: counters, connections now, limits.
  [[nodiscard]] nlohmann::json status_json() const;
};

}  // namespace bikesim::ipc::detail
