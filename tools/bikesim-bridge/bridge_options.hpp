#pragma once
// bikesim-bridge's command line (CLI11) and the defaults it takes from a bikesimd config file.
#include <string>

#include "sources.hpp"
#include "ws_server.hpp"

namespace bikesim::bridge {

struct BridgeOptions {
  std::string source = "dds";  // "dds" or "ring"
  ServerOptions server;
  RingSourceOptions ring;
  DdsSourceOptions dds;
};

// Fills `options`; returns -1 to go on, else the exit code (0 for --help, 2 bad command line, 78 bad config
// file).
int parse_bridge_options(int argc, char** argv, BridgeOptions& options);

// The viewer's files: $BIKESIM_WEB_ROOT, else the installed share/bikesim/web, else the build tree's
// web/dist.
[[nodiscard]] std::string default_web_root();

}  // namespace bikesim::bridge
