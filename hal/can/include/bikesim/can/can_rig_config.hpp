#pragma once
// hal/can takes the plain struct of [rig.can] from bikesim_rig_config (config/rig: below both the loader and
// the backends); this is its name in hal/can.
#include "bikesim/config/can_rig_config.hpp"

namespace bikesim::can {

using config::CanRigConfig;

}  // namespace bikesim::can
