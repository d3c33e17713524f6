#include "virtual_setup.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "bikesim/core/units.hpp"
#include "bikesim/sim/config_validation.hpp"
#include "bikesim/sim/rider.hpp"

namespace bikesim::tools {

void configure_virtual_rig(config::Config& cfg, const RiderOptions& o) {
  using K = sim::RiderConfig::Kind;
  auto& rider = cfg.virtual_rig.rider;
  if (o.rider == "hands-off") {
    rider.kind = K::kHandsOff;
  } else if (o.rider == "balance") {
    rider.kind = K::kBalance;
  } else if (o.rider == "torque-script") {
    if (o.torque_script.empty())
      throw std::invalid_argument("--rider torque-script needs a CSV file: --rider torque-script FILE");
    rider.kind = K::kTorqueScript;
    rider.torque_script_path = o.torque_script;
    rider.torque_script_column = o.torque_column;
  } else {
    throw std::invalid_argument(
        fmt::format("--rider '{}': must be hands-off, torque-script FILE or balance", o.rider));
  }
  if (o.balance_delay_s) {
    if (rider.kind != K::kBalance)
      throw std::invalid_argument("--rider-delay-s is a setting of --rider balance");
    rider.balance_delay_s = *o.balance_delay_s;
  }
  if (o.seed) cfg.virtual_rig.seed = *o.seed;
  cfg.virtual_rig.steering.initial_steer_rad = cfg.run.initial_state_deg[1] * core::kRadPerDeg;
  cfg.virtual_rig.steering.initial_steer_rate_radps = cfg.run.initial_state_deg[3] * core::kRadPerDeg;
  cfg.virtual_rig.speed_profile.kind = sim::SpeedProfileConfig::Kind::kConstant;
  cfg.virtual_rig.speed_profile.constant_mps = cfg.run.speed_mps;
  if (auto problem = sim::validate(cfg.virtual_rig)) throw std::invalid_argument("virtual rig: " + *problem);
}

std::unique_ptr<sim::VirtualRig> make_virtual_rig(const config::Config& cfg) {
  std::string error;
  auto rider_model = sim::make_rider(cfg.virtual_rig.rider, error);
  if (!rider_model) throw std::invalid_argument(error);
  auto rig = std::make_unique<sim::VirtualRig>(cfg.virtual_rig, std::move(rider_model));
  // Started only: the drive enables through the cycle calls (the Controller's request_enable at its first cycle).
  if (!rig->start()) throw std::runtime_error("virtual rig: " + rig->error());
  return rig;
}

}  // namespace bikesim::tools
