// bikesimd: the bikesim daemon. Runs Algorithm 1 of Lee et al. (ICSC 2017) at 1 kHz against a rig.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/config/config_error.hpp"
#include "bikesim/platform/journal.hpp"
#include "bikesim/platform/version.hpp"
#include "bikesim/tools/finite_range.hpp"
#include "bikesim/tools/stdout_check.hpp"
#include "daemon.hpp"
#include "setup_error.hpp"

namespace {

using bikesim::daemon::Daemon;
using bikesim::daemon::SetupError;

// Exit codes follow systemd's conventions (systemd.exec(5), sysexits.h; docs/codes.md). Only main() knows
// them.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // rig, ring or socket could not be brought up; the drive's enable failed
constexpr int kExitUsage = 2;    // bad command line
constexpr int kExitNoPermission = 77;  // EX_NOPERM: loop.require_rt and no RT privileges
// 78 = EX_CONFIG: bad configuration (config::kExitConfig)

int exit_code_of(SetupError::Kind kind) {
  switch (kind) {
    case SetupError::Kind::kNoRtPrivilege: return kExitNoPermission;
    case SetupError::Kind::kBadConfig: return bikesim::config::kExitConfig;
    case SetupError::Kind::kFailure: break;
  }
  return kExitFailure;
}

void print_effective_config(const bikesim::config::Config& cfg) {
  std::printf("# %s: valid; effective configuration:\n", cfg.source.c_str());
  for (const auto& drop_in : cfg.drop_ins) std::printf("# with the drop-in %s\n", drop_in.c_str());
  for (const auto& line : cfg.effective) std::printf("%s\n", line.c_str());
}

// The daemon from its set-up to its stop; every error becomes a logged line and the exit code. The Daemon is
// destroyed (motor stopped, drive disabled) before the line of a set-up error is logged.
int run_service(const bikesim::config::Config& cfg, const bikesim::daemon::DaemonOptions& options) {
  bikesim::daemon::start_service_logging(cfg);
  int code = kExitFailure;
  try {
    Daemon daemon(cfg, options);
    code = daemon.run() == Daemon::End::kStopped ? kExitOk : kExitFailure;
  } catch (const SetupError& e) {
    spdlog::critical("{}", e.what());
    code = exit_code_of(e.kind());
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
  }
  spdlog::shutdown();
  return code;
}

constexpr double kMaxDuration_s = 31'536'000.0;  // a year

// --duration counts loop cycles: 0 runs until a signal or `shutdown`; anything else must be at least one
// cycle (a value that rounded to 0 cycles used to run forever). NaN and the infinities are refused when
// parsed.
std::string duration_error(double duration_s, double rate_hz) {
  if (duration_s == 0.0 || std::llround(duration_s * rate_hz) >= 1) return {};
  return fmt::format(
      "bikesimd: --duration {}: shorter than one cycle; allowed: 0 (until a signal or shutdown) or a finite "
      "number in [{} (one cycle at loop.rate_hz = {}), {}] s",
      duration_s, 1.0 / rate_hz, rate_hz, kMaxDuration_s);
}

int run(const bikesim::daemon::DaemonOptions& options) {
  bikesim::config::Config cfg;
  try {
    cfg = bikesim::config::load_config(options.config_path);
  } catch (const bikesim::config::ConfigError& e) {
    bikesim::platform::print_error_line(std::string("bikesimd: bad configuration: ") + e.what());
    return bikesim::config::kExitConfig;
  }
  if (const std::string why = duration_error(options.duration_s, cfg.loop.rate_hz); !why.empty()) {
    bikesim::platform::print_error_line(why);
    return kExitUsage;
  }
  if (options.check_config) {
    print_effective_config(cfg);
    // A configuration printed to a full disk is not "valid, printed".
    return bikesim::tools::finish_stdout("bikesimd", kExitOk);
  }
  return run_service(cfg, options);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bikesimd: the bikesim real-time daemon.\n"
      "Runs the Whipple bicycle model, its Kalman filter and the virtual steer torque at 1 kHz against a "
      "rig\n"
      "(the built-in virtual rig or a CiA 402 drive on CAN), and publishes every cycle to a shared-memory "
      "ring\n"
      "(bikesimctl) and the pose over DDS.",
      "bikesimd"};
  app.footer(
      "Exit codes: 0 clean stop (SIGTERM, SIGINT, shutdown command, --duration), 1 rig, ring or socket could "
      "not be\n"
      "brought up (e.g. another bikesimd owns the ring), 2 bad command line, 77 loop.require_rt = true "
      "without RT\n"
      "privileges, 78 bad configuration (also: ipc.ring_path names a file that is not a ring of its own; "
      "bikesimd\n"
      "never removes it).\n"
      "\n"
      "Files: /etc/bikesim/rig.toml (the systemd unit's configuration, see bikesim.toml(5)); the state ring\n"
      "/run/bikesim/state and the control socket /run/bikesim/control.sock (defaults of [ipc]), readable and "
      "usable\n"
      "by group bikesim only.\n"
      "\n"
      "Under systemd (bikesimd.service, Type=notify) it reports READY=1 once the drive is enabled, pings the "
      "watchdog\n"
      "only while the 1 kHz loop makes progress, and logs with sd-daemon priorities (journalctl -u bikesimd "
      "-p err).");
  bikesim::daemon::DaemonOptions options;
  app.add_option("--config,-c", options.config_path, "TOML configuration file (e.g. config/virtual.toml)")
      ->required();
  app.add_flag("--check-config", options.check_config, "validate the configuration, print it, and exit");
  app.add_option("--duration", options.duration_s,
                 "stop after this many seconds, at least one loop cycle (default 0: run until SIGTERM)")
      ->check(bikesim::tools::finite_in_range(0.0, true, kMaxDuration_s));
  app.set_version_flag("--version", bikesim::platform::version_text("bikesimd"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return run(options);
}
