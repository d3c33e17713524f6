#pragma once
// A Controller on the in-process virtual rig, started (its first cycles enable the drive), for RT loop tests.
#include <memory>
#include <stdexcept>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/daemon/rig_factory.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/sim/virtual_rig.hpp"

namespace bikesim::test {

// Starts the rig (throws, failing the test, when it cannot); returns `cfg` for the next member's initialiser.
inline const config::Config& enable_rig(sim::VirtualRig& rig, const config::Config& cfg) {
  if (!rig.start()) throw std::runtime_error("virtual rig: " + rig.error());
  return cfg;
}

struct VirtualLoopFixture {
  config::Config cfg;
  std::unique_ptr<sim::VirtualRig> rig_owner;
  sim::VirtualRig& rig;
  loop::Controller controller;
  explicit VirtualLoopFixture(const std::string& toml = "")
      : cfg(config::parse_config(toml, "test.toml")),
        rig_owner(daemon::make_virtual_rig(cfg)),
        rig(*rig_owner),
        controller(loop::controller_config(enable_rig(rig, cfg)), rig) {
    controller.begin();
  }
};

}  // namespace bikesim::test
