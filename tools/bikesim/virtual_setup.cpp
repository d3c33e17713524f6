#include "virtual_setup.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "bikesim/config/choice_names.hpp"
#include "bikesim/config/rig_checks.hpp"
#include "bikesim/config/schema.hpp"
#include "bikesim/daemon/rig_factory.hpp"
#include "bikesim/sim/config_names.hpp"

namespace bikesim::tools {

void configure_virtual_rig(config::Config& cfg, const RiderOptions& o) {
  using K = sim::RiderConfig::Kind;
  using config::kRiderNames;
  auto& rider = cfg.virtual_rig.rider;
  const auto kind = sim::rider_from_name(o.rider);
  if (!kind)
    throw std::invalid_argument(fmt::format("--rider '{}': must be {}, {} FILE or {}", o.rider,
                                            kRiderNames[0], kRiderNames[1], kRiderNames[2]));
  rider.kind = *kind;
  if (rider.kind == K::kTorqueScript) {
    if (o.torque_script.empty())
      throw std::invalid_argument(
          fmt::format("--rider {0} needs a CSV file: --rider {0} FILE", kRiderNames[1]));
    rider.torque_script_path = o.torque_script;
    rider.torque_script_column = o.torque_column;
  }
  if (o.balance_delay_s) {
    if (rider.kind != K::kBalance)
      throw std::invalid_argument(fmt::format("--rider-delays-s is a setting of --rider {}", kRiderNames[2]));
    // The file key's range: a delay the config file refuses is refused here too.
    const config::Key& key = config::key_of("rig.virtual.rider", "balance_delay_s");
    const double delay_s = *o.balance_delay_s;
    if (!(std::isfinite(delay_s) && delay_s >= key.min && delay_s <= key.max))
      throw std::invalid_argument(fmt::format("--rider-delays-s {}: allowed {} s (rig.virtual.rider.{})",
                                              delay_s, config::allowed_text(key), key.name));
    rider.balance_delay_s = delay_s;
  }
  if (o.seed) cfg.virtual_rig.seed = *o.seed;
  config::follow_initial_state(cfg);
  cfg.virtual_rig.speed_profile.kind = sim::SpeedProfileConfig::Kind::kConstant;
  cfg.virtual_rig.speed_profile.constant_mps = cfg.run.speed_mps;
  try {
    config::check_virtual_rig(cfg.virtual_rig);
  } catch (const config::ConfigError& e) {
    throw std::invalid_argument(std::string("virtual rig: ") + e.what());
  }
}

std::unique_ptr<sim::VirtualRig> make_started_virtual_rig(const config::Config& cfg) {
  auto rig = daemon::make_virtual_rig(cfg);
  // Started only: the drive enables through the cycle calls (the Controller's request_enable at its first
  // cycle).
  if (!rig->start()) throw std::runtime_error("virtual rig: " + rig->error());
  return rig;
}

}  // namespace bikesim::tools
