#pragma once
// State shared by bikesimctl's subcommands: the global options and the exit code the chosen subcommand sets.
#include <string>

namespace bikesim::ctl {

// Exit codes (also listed in `bikesimctl --help`).
enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,        // I/O or unexpected error
  kExitUsage = 2,        // bad command line (CLI11)
  kExitNotRunning = 3,   // no daemon: no ring / stale heartbeat / socket refused
  kExitRejected = 4,     // the daemon answered {"ok":false,...}
  kExitSamplesLost = 5,  // record: samples were overwritten before they could be written
  kExitRestarted = 6,    // record: the daemon restarted during the recording
  kExitUnknown = 7,      // no reply in time: the command's outcome is unknown (check status)
  kExitNoChange = 8,     // the command was allowed, but the daemon already was in the state it asks for
  kExitAborted = 9,      // trial run: aborted (Ctrl-C); the run folder says so
  kExitConfig = 78,      // the --config file is bad (EX_CONFIG)
};

struct CtlContext {
  // Resolved before any subcommand runs (main.cpp, lookup order of config/daemon_paths.hpp).
  std::string ring_path;
  std::string socket_path;
  std::string config_path;
  bool json = false;
  double max_heartbeat_age_s = 2.0;
  int exit_code = kExitOk;
  // Set by a state-changing command once the daemon decided (or nothing more can be known): then the exit
  // code is that outcome even when stdout cannot be written, and this says it on stderr (docs/codes.md).
  std::string command_outcome;
};

}  // namespace bikesim::ctl
