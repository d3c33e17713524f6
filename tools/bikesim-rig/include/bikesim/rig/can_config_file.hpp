#pragma once
// Reads the [rig.can] table of a bikesim TOML file into CanRigConfig (keys = field names, 1:1) for the tools of
// this folder; unknown keys and wrong types are errors naming the key. The daemon's own loader (config/) maps the
// same keys.
#include <optional>
#include <string>

#include "bikesim/can/can_rig_config.hpp"

namespace bikesim::rig {

// Missing file table [rig.can]: defaults. Errors: "<file>: rig.can.<key> = <value>: allowed ...".
std::optional<can::CanRigConfig> load_can_rig_config(const std::string& path, std::string& error);
std::optional<can::CanRigConfig> parse_can_rig_config(const std::string& toml_text, const std::string& source,
                                                      std::string& error);

}  // namespace bikesim::rig
