#pragma once
// The tools of this folder read the same TOML files as bikesimd, through the project's loader (config/):
// [rig.can] gives CanRigConfig (node ids, scale factors, timeouts) and [rig.virtual] the plant of the
// emulator. Missing sections keep their defaults; unknown keys and bad values are errors naming the file, the
// key and what is allowed.
#include <optional>
#include <string>

#include "bikesim/can/can_rig_config.hpp"
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::rig {

// Exit code of the tools on a bad --config: EX_CONFIG, as bikesimd and bikesim (config::kExitConfig).
inline constexpr int kExitBadConfig = 78;
// Exit code on a bad command line (as every bikesim tool).
inline constexpr int kExitUsage = 2;

struct RigToolConfig {
  can::CanRigConfig can{};
  sim::VirtualRigConfig plant{};
};

std::optional<RigToolConfig> load_rig_tool_config(const std::string& path, std::string& error);
std::optional<RigToolConfig> parse_rig_tool_config(const std::string& toml_text, const std::string& source,
                                                   std::string& error);
// [rig.can] only.
std::optional<can::CanRigConfig> load_can_rig_config(const std::string& path, std::string& error);
// A tool's --config: the defaults when `path` is empty, else the file's [rig.can]. On an error prints
// "<tool>: bad configuration: <error>" to stderr and returns nothing (the tool then exits kExitBadConfig).
std::optional<can::CanRigConfig> can_rig_config_for_tool(const std::string& path, const char* tool);

}  // namespace bikesim::rig
