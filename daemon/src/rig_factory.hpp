#pragma once
// Builds the configured rig backend (rig.backend = "virtual" | "can").
#include <memory>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/hal/rig.hpp"

namespace bikesim::daemon {

// Throws std::runtime_error with a message naming the backend and the cause.
std::unique_ptr<hal::Rig> make_rig(const config::Config& cfg);

}  // namespace bikesim::daemon
