#pragma once
// The virtual rig of an offline run (bikesim simulate / sweep): the rider, its settings and the rig's noise
// seed applied to a configuration, and the rig built from it.
#include <memory>
#include <optional>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/sim/virtual_rig.hpp"

namespace bikesim::tools {

struct RiderOptions {
  std::string rider = "hands-off";         // hands-off | torque-script | balance
  std::string torque_script;               // CSV for the torque-script rider
  std::string torque_column;               // its column (default T_Nm, else T_delta_Nm)
  std::optional<double> balance_delay_s;   // balance rider's delay (default: rig.virtual.rider)
  std::optional<unsigned long long> seed;  // virtual rig noise seed
};

// Sets rider, seed, initial handlebar state and a constant roller speed of cfg.run; throws
// std::invalid_argument.
void configure_virtual_rig(config::Config& cfg, const RiderOptions& o);

// The VirtualRig of daemon::make_virtual_rig, started (the Controller enables its drive); throws
// std::invalid_argument / std::runtime_error.
[[nodiscard]] std::unique_ptr<sim::VirtualRig> make_started_virtual_rig(const config::Config& cfg);

}  // namespace bikesim::tools
