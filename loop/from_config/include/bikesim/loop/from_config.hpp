#pragma once
// The one place that knows both the configuration file (config::Config) and what the loop takes: bikesimd,
// `bikesim simulate`, the tests and the benches build the loop's plain settings here, so bikesim_loop itself
// depends on neither the TOML reader nor a rig backend.
#include "bikesim/config/config.hpp"
#include "bikesim/loop/controller_config.hpp"
#include "bikesim/loop/rt_setup.hpp"

namespace bikesim::loop {

[[nodiscard]] ControllerConfig controller_config(const config::Config& cfg);
[[nodiscard]] RtSetupConfig rt_setup_config(const config::LoopConfig& loop);

}  // namespace bikesim::loop
