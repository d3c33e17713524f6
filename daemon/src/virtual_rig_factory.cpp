#include <stdexcept>
#include <string>

#include "bikesim/daemon/rig_factory.hpp"
#include "bikesim/sim/rider.hpp"

namespace bikesim::daemon {

std::unique_ptr<sim::VirtualRig> make_virtual_rig(const config::Config& cfg) {
  std::string error;
  auto rider = sim::make_rider(cfg.virtual_rig.rider, error);
  if (!rider) throw std::invalid_argument("rig.virtual.rider: " + error);
  return std::make_unique<sim::VirtualRig>(cfg.virtual_rig, std::move(rider));
}

}  // namespace bikesim::daemon
