#pragma once
// The tables of the schema with their TOML paths, one function per file that describes them: the daemon's own
// tables (schema_daemon.cpp), [rig.virtual] and its sub-tables (schema_virtual_rig.cpp), [rig.can]
// (schema_can_rig.cpp).
#include <span>

#include "bikesim/config/schema.hpp"

namespace bikesim::config::schema_detail {

std::span<const Section> daemon_sections();
std::span<const Section> virtual_rig_sections();
std::span<const Section> can_rig_sections();

}  // namespace bikesim::config::schema_detail
