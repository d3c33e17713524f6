#pragma once
// Firmware profiles: `profile = "NAME"` at the top of a config file declares that it reproduces one firmware
// era of the original rig (config/profiles/NAME.toml). The loader then refuses any value that contradicts the
// profile, so a drop-in or an edit cannot silently turn it into a combination that never ran on the rig.
#include <string>

namespace bikesim::config {

struct Config;

// Throws ConfigError naming the key, its value and the profile's value when `c` contradicts `c.profile`.
void check_profile(const Config& c, const std::string& shown_source);

}  // namespace bikesim::config
