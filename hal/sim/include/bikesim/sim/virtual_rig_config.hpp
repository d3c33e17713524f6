#pragma once
// hal/sim takes the plain structs of the virtual rig's configuration from bikesim_rig_config (config/rig:
// below both the loader and the backends); these are their names in hal/sim.
#include "bikesim/config/virtual_rig_config.hpp"

namespace bikesim::sim {

using config::DriveConfig;
using config::kMaxFoawWindow;
using config::kMaxRiderDelaySamples;
using config::kMaxSpeedTablePoints;
using config::RearWheelEncoderConfig;
using config::RiderConfig;
using config::SpeedProfileConfig;
using config::SteerEncoderConfig;
using config::SteeringAssemblyConfig;
using config::TorqueSensorConfig;
using config::VirtualRigConfig;
using core::kPi;

}  // namespace bikesim::sim
