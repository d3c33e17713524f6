#pragma once
// The checks of the rig structs that involve several fields, or limits of the backends' own implementation,
// which the schema's per-key ranges cannot express (the sensor spring's sub-step stability, the ADC zero
// against its bits, the rider's delay buffer, distinct CAN node ids, ...). They throw ConfigError naming the
// field by its path in the section ("steering.sensor_stiffness_Nm_per_rad", "can.drive_node_id"), its value
// and what is allowed; the loader prefixes the file and the table. The backends call them again at start(),
// for configs built in code.
#include "bikesim/config/can_rig_config.hpp"
#include "bikesim/config/config_error.hpp"
#include "bikesim/config/virtual_rig_config.hpp"

namespace bikesim::config {

void check_virtual_rig(const VirtualRigConfig& c);
void check_can_rig(const CanRigConfig& c);

}  // namespace bikesim::config
