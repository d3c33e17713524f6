#pragma once
// The [rig.virtual] and [rig.can] sections: mapped 1:1 onto the backends' config structs.
#include "bikesim/config/table_reader.hpp"

namespace bikesim::config {

struct Config;
void read_rig_sections(TableReader& rig, Config& c);

}  // namespace bikesim::config
