// bikesimctl set-speed | reset | pause | resume | perturb | clear-fault | shutdown: one request on the
// control socket with a deadline, then (unless --no-wait) the loop's decision: applied / no change /
// rejected, or, when no reply comes, "outcome unknown" (docs/design.md §14).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>
#include <vector>

#include "bikesim/ipc/clock.hpp"
#include "bikesim/ipc/control_client.hpp"
#include "bikesim/ipc/control_protocol.hpp"
#include "commands.hpp"

namespace bikesim::ctl {

namespace {

using nlohmann::json;

constexpr std::chrono::milliseconds kReplyGrace{
    500};  // the loop's decision reaches us this long after a deadline

// The reply is the loop's decision (docs/design.md §14); each outcome has its own wording and exit code.
int report_outcome(CtlContext& ctx, const std::string& cmd, const json& r) {
  if (ctx.json) std::printf("%s\n", r.dump().c_str());
  const std::string outcome = r.value("outcome", "");
  const auto cycle = static_cast<unsigned long long>(r.value("cycle", std::uint64_t{0}));
  const auto seq = static_cast<unsigned long long>(r.value("seq", std::uint64_t{0}));
  const std::string said = outcome == "no change" ? "changed nothing (no change)" : "was " + outcome;
  ctx.command_outcome = r.value("ok", false)
                            ? fmt::format("the command {} (cycle {}, seq {})", said, cycle, seq)
                            : "the command was rejected (not applied)";
  if (!r.value("ok", false)) {
    if (!ctx.json)
      std::fprintf(stderr, "bikesimctl: %s rejected (not applied): %s\n", cmd.c_str(),
                   r.value("error", "?").c_str());
    return kExitRejected;
  }
  if (ctx.json) return outcome == "no change" ? kExitNoChange : kExitOk;
  if (outcome == "applied") {
    std::printf("%s: applied by the loop at cycle %llu (seq %llu)\n", cmd.c_str(), cycle, seq);
  } else if (outcome == "no change") {
    std::printf("%s: no change: the daemon already is in the state it asks for (cycle %llu, seq %llu)\n",
                cmd.c_str(), cycle, seq);
    return kExitNoChange;
  } else if (outcome == "accepted") {
    std::printf("%s: accepted (seq %llu): the daemon is stopping (motor stopped, drive disabled)\n",
                cmd.c_str(), seq);
  } else {
    std::printf("%s: %s (seq %llu)\n", cmd.c_str(), outcome.c_str(), seq);
  }
  return kExitOk;
}

int send_command(CtlContext& ctx, const AckOptions& ack, json request) {
  auto client = ipc::ControlClient::connect(ctx.socket_path);
  if (!client) {
    const auto code = client.error().code;
    const bool not_running = code == ipc::ErrorCode::kMissing || code == ipc::ErrorCode::kConnectionRefused;
    std::fprintf(stderr, "bikesimctl: %s%s\n", not_running ? "bikesimd is not running: " : "",
                 client.error().message.c_str());
    return not_running ? kExitNotRunning : kExitError;
  }
  const std::string cmd = request.value("cmd", "");
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(ack.ack_timeout_s * 1000.0));
  // The loop drops the command if it takes it after this: a reply that never comes can mean "not applied
  // yet".
  request["deadline_ns"] = ipc::monotonic_ns() + static_cast<std::uint64_t>(timeout.count()) * 1'000'000ull;
  if (ack.at_cycle) request["at_cycle"] = *ack.at_cycle;
  if (ack.no_wait) {
    auto sent = client->send_only(request);
    if (!sent) {
      std::fprintf(stderr, "bikesimctl: %s\n", sent.error().message.c_str());
      return kExitError;
    }
    if (!ctx.json) std::printf("%s: sent; its outcome was not awaited (--no-wait)\n", cmd.c_str());
    ctx.command_outcome = "the command was sent; its outcome was not awaited (--no-wait)";
    return kExitOk;
  }
  auto response = client->request(request, timeout + kReplyGrace);
  // at_cycle: first "scheduled" (the loop holds it for that cycle), then its final outcome at that cycle.
  while (response && response.value().value("outcome", "") == "scheduled") {
    if (!ctx.json) {
      std::printf("%s: scheduled by the loop for cycle %llu (seq %llu)\n", cmd.c_str(),
                  static_cast<unsigned long long>(response.value().value("cycle", std::uint64_t{0})),
                  static_cast<unsigned long long>(response.value().value("seq", std::uint64_t{0})));
      std::fflush(stdout);
    }
    auto next = client->receive(timeout + kReplyGrace);
    if (!next) {
      response = next.error();
    } else if (!next.value()) {
      response = ipc::Error{ipc::ErrorCode::kIo, "no decision within the wait after it was scheduled"};
    } else {
      response = std::move(*next.value());
    }
  }
  if (!response) {
    std::fprintf(
        stderr,
        "bikesimctl: %s: outcome unknown: %s. The loop drops the command if it takes it after its "
        "deadline (%.1f s after sending), but it may have applied it before; check `bikesimctl status`\n",
        cmd.c_str(), response.error().message.c_str(), ack.ack_timeout_s);
    ctx.command_outcome = "the command's outcome is unknown";
    return kExitUnknown;
  }
  return report_outcome(ctx, cmd, response.value());
}

}  // namespace

int run_set_speed(CtlContext& ctx, const AckOptions& ack, double speed_mps) {
  return send_command(ctx, ack, json{{"cmd", "set_speed"}, {"speed_mps", speed_mps}});
}

int run_reset(CtlContext& ctx, const AckOptions& ack, const std::vector<double>& x0_deg) {
  json request{{"cmd", "reset"}};
  if (!x0_deg.empty()) request["x0_deg"] = x0_deg;
  return send_command(ctx, ack, request);
}

int run_plain_command(CtlContext& ctx, const AckOptions& ack, const std::string& cmd) {
  return send_command(ctx, ack, json{{"cmd", cmd}});
}

int run_perturb(CtlContext& ctx, const AckOptions& ack, const PerturbOptions& opt) {
  if (!opt.roll && !opt.steer) {
    std::fprintf(stderr, "bikesimctl perturb: choose --roll or --steer\n");
    return kExitUsage;
  }
  return send_command(ctx, ack,
                      json{{"cmd", "perturb"},
                           {"kind", opt.roll ? "roll" : "steer"},
                           {"amplitude_Nm", opt.amplitude_Nm},
                           {"duration_s", opt.duration_s},
                           {"shape", opt.shape}});
}

}  // namespace bikesim::ctl
