// bikesimd: the bikesim daemon. Runs Algorithm 1 of Lee et al. (ICSC 2017) at 1 kHz against a rig.
#include <CLI/CLI.hpp>

#include "daemon_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "bikesimd: the bikesim real-time daemon.\n"
      "Runs the Whipple bicycle model, its Kalman filter and the virtual steer torque at 1 kHz against a rig\n"
      "(the built-in virtual rig or a CiA 402 drive on CAN), and publishes every cycle to a shared-memory ring\n"
      "(bikesimctl) and the pose over DDS.",
      "bikesimd"};
  bikesim::daemon::DaemonOptions options;
  app.add_option("--config,-c", options.config_path, "TOML configuration file (e.g. config/virtual.toml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_flag("--check-config", options.check_config, "validate the configuration, print it, and exit");
  app.add_option("--duration", options.duration_s, "stop after this many seconds (default: run until SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return bikesim::daemon::run_daemon(options);
}
