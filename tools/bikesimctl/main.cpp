// bikesimctl: watch and control a running bikesimd (docs/design.md §7, §8, §10).
// It reads the daemon's state ring (read-only shared memory) and talks to its control socket.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>

#include "bikesim/config/config_error.hpp"
#include "bikesim/config/daemon_paths.hpp"
#include "bikesim/platform/version.hpp"
#include "bikesim/tools/finite_range.hpp"
#include "bikesim/tools/stdout_check.hpp"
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

std::optional<ipc::StateRingReader> attach_or_explain(CtlContext& ctx,
                                                      const ipc::RingReaderOptions& options) {
  auto r = ipc::StateRingReader::attach(ctx.ring_path, options);
  if (r.ok()) return std::move(r.value());
  const auto code = r.error().code;
  const bool not_running =
      code == ipc::ErrorCode::kMissing || code == ipc::ErrorCode::kStale || code == ipc::ErrorCode::kNotReady;
  std::fprintf(stderr, "bikesimctl: %s%s\n", not_running ? "bikesimd is not running: " : "",
               r.error().message.c_str());
  if (code == ipc::ErrorCode::kMissing) {
    std::fprintf(
        stderr,
        "  (looked for the state ring at %s; use --ring PATH, BIKESIM_RING or --config FILE to change)\n",
        ctx.ring_path.c_str());
  }
  ctx.exit_code = not_running ? kExitNotRunning : kExitError;
  return std::nullopt;
}

namespace {

// --ring/--socket (or their environment variables) win; else --config FILE's [ipc]; else the daemon's
// defaults.
void resolve_daemon_paths(CtlContext& ctx, const CLI::Option& ring, const CLI::Option& socket) {
  const config::DaemonPaths found = config::daemon_paths(ctx.config_path);
  if (ring.count() == 0) ctx.ring_path = found.ring_path;
  if (socket.count() == 0) ctx.socket_path = found.control_socket;
}

}  // namespace

int run(int argc, char** argv);

}  // namespace bikesim::ctl

int main(int argc, char** argv) {
  try {
    return bikesim::ctl::run(argc, argv);
  } catch (const bikesim::config::ConfigError& e) {
    std::fprintf(stderr, "bikesimctl: bad configuration (--config): %s\n", e.what());
    return 78;
  }
}

int bikesim::ctl::run(int argc, char** argv) {
  CtlContext ctx;
  CLI::App app{
      "bikesimctl: watch and control a running bikesimd (the 1 kHz bicycle simulator daemon).\n"
      "\n"
      "Reading (status, watch, stats, record) uses the daemon's state ring in shared memory; it never "
      "disturbs\n"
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
      "Finding the daemon: --ring/--socket (or BIKESIM_RING/BIKESIM_SOCKET) if given; else the [ipc] keys "
      "of\n"
      "--config FILE (or BIKESIM_CONFIG); else the defaults of bikesimd, /run/bikesim/state and\n"
      "/run/bikesim/control.sock, which the installed service and tools/run-main use.\n"
      "\n"
      "Exit codes: 0 ok, 1 error, 2 bad command line, 3 bikesimd not running, 4 command rejected,\n"
      "5 record lost samples, 6 daemon restarted during record, 7 no reply in time: outcome unknown,\n"
      "8 no change (the daemon already was in the state the command asks for), 9 trial aborted,\n"
      "78 the --config file is bad.",
      "bikesimctl"};
  app.require_subcommand(1);
  const config::DaemonPaths defaults = config::daemon_paths("");
  auto* ring = app.add_option("--ring", ctx.ring_path,
                              "State ring file of the daemon [default: from --config, else " +
                                  defaults.ring_path + "]")
                   ->envname("BIKESIM_RING");
  auto* socket = app.add_option("--socket", ctx.socket_path,
                                "Control socket of the daemon [default: from --config, else " +
                                    defaults.control_socket + "]")
                     ->envname("BIKESIM_SOCKET");
  app.add_option("--config", ctx.config_path,
                 "The daemon's configuration file: take the ring and socket from [ipc]")
      ->envname("BIKESIM_CONFIG");
  app.parse_complete_callback([&ctx, ring, socket] { resolve_daemon_paths(ctx, *ring, *socket); });
  app.add_flag("--json", ctx.json, "Print machine-readable JSON instead of text");
  app.add_option("--max-heartbeat-age-s", ctx.max_heartbeat_age_s,
                 "Consider the daemon dead when its heartbeat is older than this [s], or at once when its "
                 "pid is gone "
                 "(0: neither check; post-mortem reads)")
      ->capture_default_str()
      ->check(bikesim::tools::finite_in_range(0.0, true, 3600.0));

  add_status_commands(app, ctx);
  add_record_command(app, ctx);
  add_trial_command(app, ctx);
  add_control_commands(app, ctx);
  add_calibrate_commands(app, ctx);
  add_dds_commands(app, ctx);  // extension point: tools/bikesimctl/dds_commands.cpp

  app.set_version_flag("--version", bikesim::platform::version_text("bikesimctl"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return bikesim::tools::finish_stdout("bikesimctl", rc == 0 ? 0 : kExitUsage);
  }
  return bikesim::tools::finish_stdout_after_command("bikesimctl", ctx.exit_code,
                                                     ctx.command_outcome.c_str());
}
