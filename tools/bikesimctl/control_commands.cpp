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
#include "bikesim/tools/finite_range.hpp"
#include "commands.hpp"

namespace bikesim::ctl {

namespace {

using nlohmann::json;

struct AckOptions {
  bool no_wait = false;
  double ack_timeout_s = 2.0;
  std::optional<std::uint64_t> at_cycle;
};
AckOptions g_ack;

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

int send_command(CtlContext& ctx, json request, bool wait_for_outcome) {
  auto client = ipc::ControlClient::connect(ctx.socket_path);
  if (!client) {
    const auto code = client.error().code;
    const bool not_running = code == ipc::ErrorCode::kMissing || code == ipc::ErrorCode::kConnectionRefused;
    std::fprintf(stderr, "bikesimctl: %s%s\n", not_running ? "bikesimd is not running: " : "",
                 client.error().message.c_str());
    return not_running ? kExitNotRunning : kExitError;
  }
  const std::string cmd = request.value("cmd", "");
  const auto timeout = std::chrono::milliseconds(static_cast<std::int64_t>(g_ack.ack_timeout_s * 1000.0));
  // The loop drops the command if it takes it after this: a reply that never comes can mean "not applied
  // yet".
  request["deadline_ns"] = ipc::monotonic_ns() + static_cast<std::uint64_t>(timeout.count()) * 1'000'000ull;
  if (g_ack.at_cycle) request["at_cycle"] = *g_ack.at_cycle;
  if (!wait_for_outcome || g_ack.no_wait) {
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
        cmd.c_str(), response.error().message.c_str(), g_ack.ack_timeout_s);
    ctx.command_outcome = "the command's outcome is unknown";
    return kExitUnknown;
  }
  return report_outcome(ctx, cmd, response.value());
}

}  // namespace

constexpr double kMaxAckTimeout_s = 3600.0;

using tools::finite_in_range;

void add_control_commands(CLI::App& app, CtlContext& ctx) {
  auto add_wait_options = [](CLI::App* sub) {
    sub->add_flag("--no-wait", g_ack.no_wait, "Send the command and do not wait for the loop's decision");
    sub->add_option(
           "--ack-timeout-s", g_ack.ack_timeout_s,
           "The command's deadline: the loop must take it within this time, else it is dropped, never "
           "applied; also how long to wait for the decision (0, 3600] [s]")
        ->capture_default_str()
        ->check(finite_in_range(0.0, false, kMaxAckTimeout_s));
  };

  static double speed_mps = 0.0;
  auto* set_speed = app.add_subcommand("set-speed", "Set the virtual bicycle's forward speed");
  set_speed->add_option("speed_mps", speed_mps, "Speed [m/s] (range from the daemon's config)")->required();
  add_wait_options(set_speed);
  set_speed->callback([&ctx] {
    ctx.exit_code = send_command(ctx, json{{"cmd", "set_speed"}, {"speed_mps", speed_mps}}, true);
  });

  static std::vector<double> x0_deg;
  auto* reset = app.add_subcommand("reset", "Reset the virtual bicycle (upright, or to --x0-deg)");
  reset
      ->add_option("--x0-deg", x0_deg,
                   "Initial state phi,delta [deg],phidot,deltadot [deg/s], e.g. 22.72,13.15,29.94,42.86")
      ->delimiter(',')
      ->expected(4);
  add_wait_options(reset);
  reset->callback([&ctx] {
    json request{{"cmd", "reset"}};
    if (!x0_deg.empty()) request["x0_deg"] = x0_deg;
    ctx.exit_code = send_command(ctx, request, true);
  });

  for (const auto& [name, cmd, help] :
       {std::tuple{"pause", "pause", "Pause the simulation (handlebars held still)"},
        std::tuple{"resume", "resume", "Resume a paused simulation"},
        std::tuple{"clear-fault", "clear_fault", "Clear a FAULT after its cause was fixed"}}) {
    auto* sub = app.add_subcommand(name, help);
    add_wait_options(sub);
    const std::string command = cmd;
    sub->callback([&ctx, command] { ctx.exit_code = send_command(ctx, json{{"cmd", command}}, true); });
  }

  auto* shutdown = app.add_subcommand("shutdown", "Stop the daemon (motor stopped, drive disabled)");
  shutdown->callback([&ctx] { ctx.exit_code = send_command(ctx, json{{"cmd", "shutdown"}}, true); });

  static bool roll = false, steer = false;
  static double amplitude_Nm = 0.0, duration_s = 0.0;
  static std::string perturb_shape = "rectangular";
  auto* perturb = app.add_subcommand("perturb", "Apply a torque pulse to the virtual bicycle");
  auto* roll_flag = perturb->add_flag("--roll", roll, "Roll-torque pulse (T_phi: a push sideways)");
  auto* steer_flag = perturb->add_flag("--steer", steer, "Steer-torque pulse (added to T_delta)");
  roll_flag->excludes(steer_flag);
  perturb->add_option("--amplitude-nm", amplitude_Nm, "Torque [N m] (sign = direction)")->required();
  perturb->add_option("--duration-s", duration_s, "Pulse length [s]")->required();
  add_wait_options(perturb);
  perturb->add_option("--shape", perturb_shape, "Pulse shape: rectangular or half-sine")
      ->check(CLI::IsMember({"rectangular", "half-sine"}))
      ->capture_default_str();
  for (CLI::App* sub : {perturb, set_speed}) {
    sub->add_option(
        "--at-cycle", g_ack.at_cycle,
        "Apply it before the sample of this loop cycle (rejected if the loop is past it); the reply "
        "comes then, so --ack-timeout-s must reach that far");
  }
  perturb->callback([&ctx] {
    if (!roll && !steer) {
      std::fprintf(stderr, "bikesimctl perturb: choose --roll or --steer\n");
      ctx.exit_code = kExitUsage;
      return;
    }
    ctx.exit_code = send_command(ctx,
                                 json{{"cmd", "perturb"},
                                      {"kind", roll ? "roll" : "steer"},
                                      {"amplitude_Nm", amplitude_Nm},
                                      {"duration_s", duration_s},
                                      {"shape", perturb_shape}},
                                 true);
  });
}

}  // namespace bikesim::ctl
