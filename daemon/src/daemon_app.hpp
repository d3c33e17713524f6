#pragma once
#include <string>

namespace bikesim::daemon {

struct DaemonOptions {
  std::string config_path;
  bool check_config = false;
  double duration_s = 0.0;  // 0: until SIGTERM/SIGINT or a shutdown command
};

// Exit codes follow systemd's conventions (systemd.exec(5), sysexits.h).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;    // rig, ring or socket could not be brought up
inline constexpr int kExitNoPermission = 77;  // EX_NOPERM: loop.require_rt and no RT privileges
// 78 = EX_CONFIG: bad configuration (config::kExitConfig)

int run_daemon(const DaemonOptions& options);

}  // namespace bikesim::daemon
