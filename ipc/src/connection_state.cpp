#include "connection_state.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace bikesim::ipc::detail {

namespace {

ConnectionLimits limits_from(const ControlServerOptions& o) {
  ConnectionLimits l;
  l.max_clients = o.max_clients;
  l.max_per_uid = o.max_clients_per_uid;
  l.probation_slots = o.probation_slots;
  l.idle_timeout =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.idle_timeout_s));
  return l;
}

}  // namespace

ConnectionState::ConnectionState(const ControlServerOptions& options) : policy(limits_from(options)) {}

int ConnectionState::poll_timeout_ms(std::optional<Clock::time_point> deadline, Clock::time_point now) const {
  auto earliest = deadline;
  const auto consider = [&](std::optional<Clock::time_point> t) {
    if (t && (!earliest || *t < *earliest)) earliest = t;
  };
  if (!accepting(now)) consider(accept_paused_until);
  for (const RateLimitedLog* log : {&log_probation, &log_evicted, &log_idle, &log_no_fds, &log_stalled})
    consider(log->report_due());
  if (!earliest) return -1;
  if (*earliest <= now) return 0;
  // Rounded up: waking a little early would find nothing due and poll again with a 0 ms timeout.
  const auto ms = std::chrono::ceil<std::chrono::milliseconds>(*earliest - now).count();
  return static_cast<int>(std::min<std::int64_t>(ms, 60'000));
}

void ConnectionState::report_logs(Clock::time_point now, bool force) {
  for (RateLimitedLog* log : {&log_probation, &log_evicted, &log_idle, &log_no_fds, &log_stalled})
    log->report(now, force);
}

ControlCounters ConnectionState::snapshot() const {
  const auto get = [](const std::atomic<std::uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  ControlCounters c;
  c.poll_wakeups = get(counters.poll_wakeups);
  c.refused_no_fds = get(counters.refused_no_fds);
  c.accept_stalls = get(counters.accept_stalls);
  c.idle_closed = get(counters.idle_closed);
  c.probation_admitted = get(counters.probation_admitted);
  c.evicted = get(counters.evicted);
  c.probation_rejected = get(counters.probation_rejected);
  return c;
}

nlohmann::json ConnectionState::status_json() const {
  nlohmann::json per_uid = nlohmann::json::object();
  for (const auto& [uid, n] : policy.regular_per_uid()) per_uid[std::to_string(uid)] = n;
  const ConnectionLimits& l = policy.limits();
  nlohmann::json j = snapshot();
  j.update({{"regular", policy.regular()},
            {"probation", policy.probation()},
            {"regular_per_uid", per_uid},
            {"max_clients", l.max_clients},
            {"max_clients_per_uid", l.max_per_uid},
            {"probation_slots", l.probation_slots},
            {"idle_timeout_s", std::chrono::duration<double>(l.idle_timeout).count()}});
  return j;
}

}  // namespace bikesim::ipc::detail
