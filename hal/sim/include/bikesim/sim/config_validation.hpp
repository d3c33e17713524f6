#pragma once
// Range checks of VirtualRigConfig: the first offending field, named by its path (e.g. "steering.upper_inertia_kgm2"),
// its value and the allowed range; nothing when valid. The TOML loader prefixes its table name.
#include <optional>
#include <string>

#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

[[nodiscard]] std::optional<std::string> validate(const VirtualRigConfig& cfg);

}  // namespace bikesim::sim
