#pragma once
// Where a reader (bikesimctl, a bridge) finds a running bikesimd: its state ring and control socket.
// Lookup order (docs/design.md §16), first match wins:
//   1. --ring PATH / --socket PATH (or $BIKESIM_RING / $BIKESIM_SOCKET): handled by the tool;
//   2. --config FILE (or $BIKESIM_CONFIG): the [ipc] keys of the daemon's configuration file;
//   3. the built-in defaults, the same ones bikesimd uses for a config without [ipc]: /run/bikesim/state and
//      /run/bikesim/control.sock (the shipped configs and the unit use them, so on an installed rig and under
//      tools/run-main no flag is needed).
#include <string>

namespace bikesim::config {

struct DaemonPaths {
  std::string ring_path;
  std::string control_socket;
  std::string source;  // "defaults" or the config file they came from
};

// Throws ConfigError (with the file named) when config_path is given but cannot be loaded.
DaemonPaths daemon_paths(const std::string& config_path);

}  // namespace bikesim::config
