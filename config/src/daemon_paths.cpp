#include "bikesim/config/daemon_paths.hpp"

#include "bikesim/config/config.hpp"

namespace bikesim::config {

DaemonPaths daemon_paths(const std::string& config_path) {
  if (config_path.empty()) {
    const IpcConfig defaults;
    return {defaults.ring_path, defaults.control_socket, "defaults"};
  }
  const Config cfg = load_config(config_path);
  return {cfg.ipc.ring_path, cfg.ipc.control_socket, cfg.source};
}

}  // namespace bikesim::config
