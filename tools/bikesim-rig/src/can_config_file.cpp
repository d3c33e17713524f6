#include "bikesim/rig/can_config_file.hpp"

#include <cstdio>

#include "bikesim/config/config.hpp"
#include "bikesim/config/config_error.hpp"

namespace bikesim::rig {
namespace {
RigToolConfig from(const config::Config& c) { return {c.can_rig, c.virtual_rig}; }
}  // namespace

std::optional<RigToolConfig> load_rig_tool_config(const std::string& path, std::string& error) {
  try {
    return from(config::load_config(path));
  } catch (const std::exception& e) {
    error = e.what();
    return std::nullopt;
  }
}

std::optional<RigToolConfig> parse_rig_tool_config(const std::string& toml_text, const std::string& source,
                                                   std::string& error) {
  try {
    return from(config::parse_config(toml_text, source));
  } catch (const std::exception& e) {
    error = e.what();
    return std::nullopt;
  }
}

std::optional<can::CanRigConfig> load_can_rig_config(const std::string& path, std::string& error) {
  auto c = load_rig_tool_config(path, error);
  if (!c) return std::nullopt;
  return c->can;
}

std::optional<can::CanRigConfig> can_rig_config_for_tool(const std::string& path, const char* tool) {
  if (path.empty()) return can::CanRigConfig{};
  std::string err;
  auto c = load_can_rig_config(path, err);
  if (!c) std::fprintf(stderr, "%s: bad configuration: %s\n", tool, err.c_str());
  return c;
}

}  // namespace bikesim::rig
