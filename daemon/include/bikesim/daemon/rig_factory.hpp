#pragma once
// The rig backends built from a configuration (library bikesim_rig_factory): make_rig for bikesimd
// (rig.backend), make_virtual_rig for bikesimd, `bikesim simulate` and the tests, so that every user builds
// the virtual rig alike.
#include <memory>

#include "bikesim/config/config.hpp"
#include "bikesim/hal/rig.hpp"
#include "bikesim/sim/virtual_rig.hpp"

namespace bikesim::daemon {

// The virtual rig of cfg.virtual_rig with its rider, not started (start() checks the config). Throws
// std::invalid_argument naming the key when the rider cannot be made (e.g. a torque script that cannot be
// read).
[[nodiscard]] std::unique_ptr<sim::VirtualRig> make_virtual_rig(const config::Config& cfg);

// The configured backend. Throws std::runtime_error (or std::invalid_argument) naming the key and the cause.
[[nodiscard]] std::unique_ptr<hal::Rig> make_rig(const config::Config& cfg);

}  // namespace bikesim::daemon
