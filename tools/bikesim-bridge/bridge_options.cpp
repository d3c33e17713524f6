#include "bridge_options.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "bikesim/config/config.hpp"
#include "bikesim/config/config_error.hpp"
#include "bikesim/config/rig_id.hpp"
#include "bikesim/platform/version.hpp"
#include "bikesim/tools/finite_range.hpp"

namespace bikesim::bridge {
namespace {

// "ADDR:PORT" -> address, port; false if malformed.
bool split_listen(const std::string& text, std::string& address, int& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  address = text.substr(0, colon);
  const std::string digits = text.substr(colon + 1);
  if (digits.empty() || digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos)
    return false;
  port = std::stoi(digits);
  return port <= 65535;
}

// The model's geometry for the viewer (serverInfo metadata; Meijaard 2007 Table 1 names, SI units).
std::string geometry_json(const core::BicycleParameters& p) {
  return nlohmann::json{{"w", p.w},   {"c", p.c},   {"lambda", p.lambda}, {"rR", p.rR}, {"rF", p.rF},
                        {"xB", p.xB}, {"zB", p.zB}, {"xH", p.xH},         {"zH", p.zH}}
      .dump();
}

void add_dds_options(CLI::App& app, dds::ParticipantOptions& p) {
  app.add_option("--domain", p.domain_id, "DDS domain id (the daemon's dds.domain_id)")
      ->envname("BIKESIM_DDS_DOMAIN")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  app.add_option(
      "--dds-profile-file", p.profile_file,
      "Fast DDS XML profile file (default: $BIKESIM_DDS_PROFILES_FILE, else the installed dds-local.xml)");
  app.add_option("--dds-profile", p.profile_name, "Participant profile in that file")->capture_default_str();
  app.add_flag(
      "--allow-remote{false}", p.confine_to_host,
      "Accept a profile that can reach other hosts (e.g. bikesim_lab in dds-lab.xml); default: refuse it");
}

// The options that only take effect after the config file is read (they override it).
struct CommandLine {
  std::string listen = "127.0.0.1:8765";
  std::string config_file;
  std::string ring_path;
  std::string rig_id;
  std::string web_root;
  int max_clients = 8;
};

void add_source_options(CLI::App& app, BridgeOptions& o, CommandLine& c) {
  app.add_option("--source", o.source,
                 "Where samples come from: dds (any host) or ring (the local state ring)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dds", "ring"}));
  app.add_option("--listen", c.listen,
                 "ADDR:PORT to serve on (0.0.0.0 = every interface; port 0 = any free port)")
      ->capture_default_str();
  app.add_option("--config", c.config_file,
                 "bikesimd config file: bicycle geometry, ring path, DDS domain, rig id")
      ->check(CLI::ExistingFile);
  app.add_option("--ring", c.ring_path,
                 "State ring path (--source ring; default: the config's ipc.ring_path)")
      ->envname("BIKESIM_RING");
  app.add_option("--rig-id", c.rig_id,
                 "Rig id of --source ring samples, and of DDS samples that carry none\n"
                 "(default: the config's dds.rig_id, else the host name)");
  app.add_option("--web-root", c.web_root, "Folder of the viewer's files")->capture_default_str();
}

void add_server_options(CLI::App& app, BridgeOptions& o, CommandLine& c) {
  app.add_option("--max-clients", c.max_clients, "WebSocket clients served at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--cycle-rate-hz", o.ring.cycle_rate_hz, "Rate of bikesim/cycle (decimated 1 kHz records)")
      ->capture_default_str()
      ->check(tools::finite_in_range(1.0, true, 1000.0));
  app.add_option("--pose-rate-hz", o.ring.pose_rate_hz, "Rate of bikesim/pose with --source ring")
      ->capture_default_str()
      ->check(tools::finite_in_range(1.0, true, 1000.0));
  app.add_option("--stall-timeout-s", o.server.stall_timeout_s,
                 "Close a client that has taken nothing for this long while data waits for it")
      ->capture_default_str()
      ->check(tools::finite_in_range(0.5, true, 3600.0));
  app.add_option("--client-queue", o.server.client_queue_frames,
                 "Frames queued per client; beyond that its oldest data frames are dropped (counted)")
      ->capture_default_str()
      ->check(CLI::Range(16, 100000));
}

// --config: the geometry, ring path, DDS domain and rig id (unless --rig-id) from bikesimd's config file;
// false (message on stderr) when it is bad.
bool apply_config_file(const CommandLine& c, BridgeOptions& o, core::BicycleParameters& parameters,
                       std::string& rig_id) {
  o.ring.ring_path = config::IpcConfig{}.ring_path;  // bikesimd's default (docs/design.md §16)
  if (c.config_file.empty()) return true;
  try {
    const auto cfg = config::load_config(c.config_file);
    parameters = cfg.parameters;
    o.ring.ring_path = cfg.ipc.ring_path;
    o.dds.participant.domain_id = static_cast<std::uint32_t>(cfg.dds.domain_id);
    if (rig_id.empty()) rig_id = cfg.dds.rig_id;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bikesim-bridge: bad configuration: %s\n", e.what());
    return false;
  }
  return true;
}

// The parsed command line over the config file's values; returns -1 to go on, else the exit code.
int resolve_options(const CommandLine& c, BridgeOptions& o) {
  if (!split_listen(c.listen, o.server.address, o.server.port)) {
    std::fprintf(stderr, "bikesim-bridge: --listen %s: expected ADDR:PORT, e.g. 127.0.0.1:8765\n",
                 c.listen.c_str());
    return 2;
  }
  core::BicycleParameters parameters = core::BicycleParameters::benchmark();
  std::string rig_id = c.rig_id;
  if (!apply_config_file(c, o, parameters, rig_id)) return 78;
  if (!c.ring_path.empty()) o.ring.ring_path = c.ring_path;
  if (rig_id.empty()) rig_id = config::host_rig_id();
  if (const std::string why = config::rig_id_problem(rig_id); !why.empty()) {
    std::fprintf(stderr, "bikesim-bridge: --rig-id \"%s\": %s\n", rig_id.c_str(), why.c_str());
    return 2;
  }
  o.ring.rig_id = o.dds.rig_id = rig_id;
  o.server.web_root = c.web_root;
  o.server.max_clients = static_cast<std::size_t>(c.max_clients);
  o.server.with_cycle = o.source == "ring";
  o.server.metadata = {{"bicycle_geometry", geometry_json(parameters)}, {"source", o.source}};
  return -1;
}

}  // namespace

std::string default_web_root() {
  if (const char* env = std::getenv("BIKESIM_WEB_ROOT"); env != nullptr && *env != '\0') return env;
  if (std::filesystem::exists(BIKESIM_WEB_INSTALLED_ROOT "/index.html")) return BIKESIM_WEB_INSTALLED_ROOT;
  return BIKESIM_WEB_BUILD_ROOT;
}

int parse_bridge_options(int argc, char** argv, BridgeOptions& o) {
  CLI::App app{
      "bikesim-bridge: bikesimd's pose (120 Hz), status and cycle records over the Foxglove WebSocket "
      "protocol v1\n"
      "(subprotocol foxglove.websocket.v1, JSON with a JSON Schema per channel), and the bikesim viewer over "
      "HTTP,\n"
      "on one port. Read-only: nothing a client sends reaches the daemon.\n"
      "Open http://127.0.0.1:8765/ in a browser, or connect Foxglove to ws://127.0.0.1:8765.",
      "bikesim-bridge"};
  CommandLine c;
  c.web_root = default_web_root();
  app.set_version_flag("--version", bikesim::platform::version_text("bikesim-bridge"));
  add_source_options(app, o, c);
  add_server_options(app, o, c);
  add_dds_options(app, o.dds.participant);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return resolve_options(c, o);
}

}  // namespace bikesim::bridge
