#include "rig_factory.hpp"

#include <stdexcept>

#include "bikesim/sim/rider.hpp"
#include "bikesim/sim/virtual_rig.hpp"

namespace bikesim::daemon {

std::unique_ptr<hal::Rig> make_rig(const config::Config& cfg) {
  if (cfg.rig_backend == "virtual") {
    std::string error;
    auto rider = sim::make_rider(cfg.virtual_rig.rider, error);
    if (!rider) throw std::runtime_error("rig.virtual.rider: " + error);
    return std::make_unique<sim::VirtualRig>(cfg.virtual_rig, std::move(rider));
  }
  throw std::runtime_error("rig.backend = \"" + cfg.rig_backend + "\": this build has no such backend");
}

}  // namespace bikesim::daemon
