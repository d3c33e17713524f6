#pragma once
// The checks of the rig structs that a per-key range cannot express: relations between fields (the sensor
// spring's sub-step stability, the ADC zero against its bits, distinct CAN node ids, heartbeat timeouts above
// their periods, the drive mode against the haptic law), limits of the backends' own buffers (the FOAW
// window, the rider's delay, the speed table) and "not 0". Each key's own range is written once, in the
// schema (config/src/schema_*.cpp), and only the loader checks it. They throw ConfigError naming the field by
// its path in the section ("steering.sensor_stiffness_Nm_per_rad", "can.drive_node_id"), its value and what
// is allowed; the loader prefixes the file and the table. The backends call them again at start().
#include "bikesim/config/can_rig_config.hpp"
#include "bikesim/config/config_error.hpp"
#include "bikesim/config/virtual_rig_config.hpp"

namespace bikesim::config {

void check_virtual_rig(const VirtualRigConfig& c);
void check_can_rig(const CanRigConfig& c);

}  // namespace bikesim::config
