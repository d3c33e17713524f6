// bikesimctl set-speed | reset | pause | resume | perturb | clear-fault | shutdown: one request on the control
// socket, then (unless --no-wait) wait until the loop acknowledges the command's seq in the state ring.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "bikesim/ipc/control_client.hpp"
#include "bikesim/ipc/control_protocol.hpp"
#include "commands.hpp"

namespace bikesim::ctl {

namespace {

using nlohmann::json;

struct AckOptions {
  bool no_wait = false;
  double ack_timeout_s = 2.0;
};
AckOptions g_ack;

int send_command(CtlContext& ctx, const json& request, bool wait_for_ack) {
  auto client = ipc::ControlClient::connect(ctx.socket_path);
  if (!client) {
    const auto code = client.error().code;
    const bool not_running = code == ipc::ErrorCode::kMissing || code == ipc::ErrorCode::kConnectionRefused;
    std::fprintf(stderr, "bikesimctl: %s%s\n", not_running ? "bikesimd is not running: " : "",
                 client.error().message.c_str());
    return not_running ? kExitNotRunning : kExitError;
  }
  auto response = client->request(request);
  if (!response) {
    std::fprintf(stderr, "bikesimctl: %s\n", response.error().message.c_str());
    return kExitError;
  }
  const json& r = response.value();
  const std::string cmd = request.value("cmd", "");
  if (ctx.json) std::printf("%s\n", r.dump().c_str());
  if (!r.value("ok", false)) {
    if (!ctx.json) std::fprintf(stderr, "bikesimctl: %s rejected: %s\n", cmd.c_str(), r.value("error", "?").c_str());
    return kExitRejected;
  }
  const std::uint64_t seq = r.value("seq", std::uint64_t{0});
  if (!wait_for_ack || g_ack.no_wait || seq == 0) {
    if (!ctx.json) std::printf("%s: accepted (seq %llu)\n", cmd.c_str(), static_cast<unsigned long long>(seq));
    return kExitOk;
  }
  // The loop writes the highest applied seq into every sample (CycleRecord::command_ack).
  auto reader = ipc::StateRingReader::attach(ctx.ring_path, default_reader_options(ctx));
  if (!reader) {
    if (!ctx.json) {
      std::printf("%s: accepted (seq %llu); cannot confirm that the loop applied it: %s\n", cmd.c_str(),
                  static_cast<unsigned long long>(seq), reader.error().message.c_str());
    }
    return kExitOk;
  }
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<std::int64_t>(g_ack.ack_timeout_s * 1000.0));
  core::CycleRecord latest;
  while (std::chrono::steady_clock::now() < deadline) {
    if (reader->latest(latest) && latest.command_ack >= seq) {
      if (!ctx.json) {
        std::printf("%s: applied by the loop at cycle %llu (seq %llu)\n", cmd.c_str(),
                    static_cast<unsigned long long>(latest.cycle), static_cast<unsigned long long>(seq));
      }
      return kExitOk;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::fprintf(stderr, "bikesimctl: %s was accepted (seq %llu) but the loop did not acknowledge it within %.1f s\n",
               cmd.c_str(), static_cast<unsigned long long>(seq), g_ack.ack_timeout_s);
  return kExitNotApplied;
}

}  // namespace

constexpr double kMaxAckTimeout_s = 3600.0;

// A number in (lo, hi] or [lo, hi]; unlike CLI::Range it refuses NaN and infinities.
CLI::Validator finite_in_range(double lo, bool lo_inclusive, double hi) {
  const std::string allowed = (lo_inclusive ? "[" : "(") + fmt::format("{}, {}]", lo, hi);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        const bool parsed = CLI::detail::lexical_cast(text, v);
        if (!parsed || !std::isfinite(v) || v < lo || (!lo_inclusive && v == lo) || v > hi)
          return fmt::format("{} is not allowed; allowed: a finite number in {}", text, allowed);
        return {};
      },
      "NUMBER in " + allowed);
}

void add_control_commands(CLI::App& app, CtlContext& ctx) {
  auto add_wait_options = [](CLI::App* sub) {
    sub->add_flag("--no-wait", g_ack.no_wait, "Do not wait for the loop to acknowledge the command");
    sub->add_option("--ack-timeout-s", g_ack.ack_timeout_s, "How long to wait for the acknowledgement (0, 3600] [s]")
        ->capture_default_str()
        ->check(finite_in_range(0.0, false, kMaxAckTimeout_s));
  };

  static double speed_mps = 0.0;
  auto* set_speed = app.add_subcommand("set-speed", "Set the virtual bicycle's forward speed");
  set_speed->add_option("speed_mps", speed_mps, "Speed [m/s] (range from the daemon's config)")->required();
  add_wait_options(set_speed);
  set_speed->callback(
      [&ctx] { ctx.exit_code = send_command(ctx, json{{"cmd", "set_speed"}, {"speed_mps", speed_mps}}, true); });

  static std::vector<double> x0_deg;
  auto* reset = app.add_subcommand("reset", "Reset the virtual bicycle (upright, or to --x0-deg)");
  reset->add_option("--x0-deg", x0_deg,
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
  shutdown->callback([&ctx] { ctx.exit_code = send_command(ctx, json{{"cmd", "shutdown"}}, false); });

  static bool roll = false, steer = false;
  static double amplitude_Nm = 0.0, duration_s = 0.0;
  auto* perturb = app.add_subcommand("perturb", "Apply a torque pulse to the virtual bicycle");
  auto* roll_flag = perturb->add_flag("--roll", roll, "Roll-torque pulse (T_phi: a push sideways)");
  auto* steer_flag = perturb->add_flag("--steer", steer, "Steer-torque pulse (added to T_delta)");
  roll_flag->excludes(steer_flag);
  perturb->add_option("--amplitude-nm", amplitude_Nm, "Torque [N m] (sign = direction)")->required();
  perturb->add_option("--duration-s", duration_s, "Pulse length [s]")->required();
  add_wait_options(perturb);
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
                                      {"duration_s", duration_s}},
                                 true);
  });
}

}  // namespace bikesim::ctl
