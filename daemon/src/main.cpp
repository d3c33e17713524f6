// bikesimd: the bikesim daemon. Runs Algorithm 1 of Lee et al. (ICSC 2017) at 1 kHz against a rig.
#include <CLI/CLI.hpp>

#include "daemon_app.hpp"
#include "bikesim/platform/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "bikesimd: the bikesim real-time daemon.\n"
      "Runs the Whipple bicycle model, its Kalman filter and the virtual steer torque at 1 kHz against a rig\n"
      "(the built-in virtual rig or a CiA 402 drive on CAN), and publishes every cycle to a shared-memory ring\n"
      "(bikesimctl) and the pose over DDS.",
      "bikesimd"};
  app.footer(
      "Exit codes: 0 clean stop (SIGTERM, SIGINT, shutdown command, --duration), 1 rig, ring or socket could not be\n"
      "brought up (e.g. another bikesimd owns the ring), 2 bad command line, 77 loop.require_rt = true without RT\n"
      "privileges, 78 bad configuration (also: ipc.ring_path names a file that is not a ring of its own; bikesimd\n"
      "never removes it).\n"
      "\n"
      "Files: /etc/bikesim/rig.toml (the systemd unit's configuration, see bikesim.toml(5)); the state ring\n"
      "/run/bikesim/state and the control socket /run/bikesim/control.sock (defaults of [ipc]), readable and usable\n"
      "by group bikesim only.\n"
      "\n"
      "Under systemd (bikesimd.service, Type=notify) it reports READY=1 once the drive is enabled, pings the watchdog\n"
      "only while the 1 kHz loop makes progress, and logs with sd-daemon priorities (journalctl -u bikesimd -p err).");
  bikesim::daemon::DaemonOptions options;
  app.add_option("--config,-c", options.config_path, "TOML configuration file (e.g. config/virtual.toml)")
      ->required();
  app.add_flag("--check-config", options.check_config, "validate the configuration, print it, and exit");
  app.add_option("--duration", options.duration_s, "stop after this many seconds (default: run until SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.set_version_flag("--version", bikesim::platform::version_text("bikesimd"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return bikesim::daemon::run_daemon(options);
}
