// bikesimctl: watch and control a running bikesimd (docs/design.md §7, §8, §10).
// It reads the daemon's state ring (read-only shared memory) and talks to its control socket.
#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>

#include "commands.hpp"
#include "dds_commands.hpp"

namespace bikesim::ctl {

std::atomic<bool> g_interrupted{false};

namespace {
void on_interrupt(int) { g_interrupted.store(true); }
}  // namespace

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

ipc::RingReaderOptions default_reader_options(const CtlContext& ctx) {
  ipc::RingReaderOptions o;
  o.max_heartbeat_age = std::chrono::nanoseconds(static_cast<std::int64_t>(ctx.max_heartbeat_age_s * 1e9));
  return o;
}

std::optional<ipc::StateRingReader> attach_or_explain(CtlContext& ctx, const ipc::RingReaderOptions& options) {
  auto r = ipc::StateRingReader::attach(ctx.ring_path, options);
  if (r.ok()) return std::move(r.value());
  const auto code = r.error().code;
  const bool not_running = code == ipc::ErrorCode::kMissing || code == ipc::ErrorCode::kStale ||
                           code == ipc::ErrorCode::kNotReady;
  std::fprintf(stderr, "bikesimctl: %s%s\n", not_running ? "bikesimd is not running: " : "",
               r.error().message.c_str());
  if (code == ipc::ErrorCode::kMissing) {
    std::fprintf(stderr, "  (looked for the state ring at %s; use --ring PATH or BIKESIM_RING to change)\n",
                 ctx.ring_path.c_str());
  }
  ctx.exit_code = not_running ? kExitNotRunning : kExitError;
  return std::nullopt;
}

}  // namespace bikesim::ctl

int main(int argc, char** argv) {
  using namespace bikesim::ctl;
  CtlContext ctx;
  CLI::App app{
      "bikesimctl: watch and control a running bikesimd (the 1 kHz bicycle simulator daemon).\n"
      "\n"
      "Reading (status, watch, stats, record) uses the daemon's state ring in shared memory; it never disturbs\n"
      "the daemon. Commands (set-speed, reset, pause, ...) go to its control socket and need membership in\n"
      "group bikesim.\n"
      "\n"
      "Examples:\n"
      "  bikesimctl status                      state, speed, roll/steer, fault, loop timing\n"
      "  bikesimctl watch                       the same, refreshed 10 times a second (Ctrl-C to stop)\n"
      "  bikesimctl record run1.csv --duration 30   every 1 kHz cycle for 30 s into a CSV file\n"
      "  bikesimctl set-speed 5.5               change the virtual bicycle's forward speed [m/s]\n"
      "  bikesimctl perturb --roll --amplitude-nm 20 --duration-s 0.1   a roll-torque push\n"
      "  bikesimctl calibrate torque-zero --write   the torque sensor's zero into /etc/bikesim/rig.toml.d/\n"
      "\n"
      "Exit codes: 0 ok, 1 error, 2 bad command line, 3 bikesimd not running, 4 command rejected,\n"
      "5 record lost samples, 6 daemon restarted during record, 7 command not acknowledged by the loop.",
      "bikesimctl"};
  app.require_subcommand(1);
  app.add_option("--ring", ctx.ring_path, "State ring file of the daemon")
      ->envname("BIKESIM_RING")
      ->capture_default_str();
  app.add_option("--socket", ctx.socket_path, "Control socket of the daemon")
      ->envname("BIKESIM_SOCKET")
      ->capture_default_str();
  app.add_flag("--json", ctx.json, "Print machine-readable JSON instead of text");
  app.add_option("--max-heartbeat-age-s", ctx.max_heartbeat_age_s,
                 "Consider the daemon dead when its heartbeat is older than this [s] (0: never)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);

  add_status_commands(app, ctx);
  add_record_command(app, ctx);
  add_control_commands(app, ctx);
  add_calibrate_commands(app, ctx);
  add_dds_commands(app, ctx);  // extension point: tools/bikesimctl/dds_commands.cpp

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  return ctx.exit_code;
}
