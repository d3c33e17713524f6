#include "bikesim/config/profiles.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <vector>

#include "bikesim/config/config.hpp"
#include "bikesim/core/units.hpp"

namespace bikesim::config {

namespace {

constexpr double kDeg = core::kRadPerDeg;

struct Pin {
  const char* key;
  std::string wanted;                             // as written in the profile
  std::function<std::string(const Config&)> got;  // the configured value, formatted like `wanted`
};

std::string num(double v) { return fmt::format("{}", std::round(v * 1e9) / 1e9); }
std::string str(const std::string& v) { return "\"" + v + "\""; }
std::string law_name(core::HapticLaw law) {
  return std::string(kHapticLawNames[static_cast<std::size_t>(law)]);
}
std::string fit_name(bool best_fit) { return std::string(kFoawFitNames[best_fit ? 1 : 0]); }

// Shared by both eras (rig-facts.md): g = 9.80665, and the firmware's speed handling (best-fit FOAW of 32
// samples and 3 counts, a 5-sample moving average, re-discretization when v changed by 0.1 m/s).
std::vector<Pin> firmware_pins() {
  return {
      {"model.parameters.g", num(9.80665), [](const Config& c) { return num(c.parameters.g); }},
      {"simulator.speed_quantum_mps", num(0.1),
       [](const Config& c) { return num(c.simulator.speed_quantum_mps); }},
      {"rig.can.speed_foaw_fit", str("best"),
       [](const Config& c) { return str(fit_name(c.can_rig.speed_foaw_best_fit)); }},
      {"rig.can.speed_window_cycles", num(32),
       [](const Config& c) { return num(c.can_rig.speed_window_cycles); }},
      {"rig.can.speed_foaw_error_counts", num(3),
       [](const Config& c) { return num(c.can_rig.speed_foaw_error_counts); }},
      {"rig.can.speed_average_samples", num(5),
       [](const Config& c) { return num(c.can_rig.speed_average_samples); }},
      {"rig.virtual.rear_wheel.foaw_fit", str("best"),
       [](const Config& c) { return str(fit_name(c.virtual_rig.rear_wheel.foaw_best_fit)); }},
      {"rig.virtual.rear_wheel.average_samples", num(5),
       [](const Config& c) { return num(c.virtual_rig.rear_wheel.average_samples); }},
  };
}

std::vector<Pin> profile_pins(const std::string& profile) {
  std::vector<Pin> pins = firmware_pins();
  const bool march = profile == "icsc2017";
  // March 2017 (Fig. 3a): eq. 3 with 0.1314, q = 1, r = 1e-3, +-100 deg/s. September 2017: torque-ratio with
  // 0.0828 / 0.0413, q = 10, r = 1, +-300 deg/s (rig-facts.md).
  pins.push_back({"simulator.haptic_law", str(march ? "eq3" : "torque-ratio"),
                  [](const Config& c) { return str(law_name(c.simulator.haptic_law)); }});
  pins.push_back({"simulator.upper_assembly_inertia_kgm2", num(march ? 0.1314 : 0.0413),
                  [](const Config& c) { return num(c.simulator.upper_assembly_inertia_kgm2); }});
  pins.push_back({"simulator.kalman_q", num(march ? 1.0 : 10.0),
                  [](const Config& c) { return num(c.simulator.noise.q); }});
  pins.push_back({"simulator.kalman_r", num(march ? 1e-3 : 1.0),
                  [](const Config& c) { return num(c.simulator.noise.r); }});
  pins.push_back({"safety.steer_rate_max_degps", num(march ? 100.0 : 300.0),
                  [](const Config& c) { return num(c.simulator.max_steer_rate_radps / kDeg); }});
  if (!march) {
    pins.push_back({"simulator.full_assembly_inertia_kgm2", num(0.0828),
                    [](const Config& c) { return num(c.simulator.full_assembly_inertia_kgm2); }});
  }
  return pins;
}

}  // namespace

void check_profile(const Config& c, const std::string& shown_source) {
  if (c.profile.empty()) return;
  for (const Pin& pin : profile_pins(c.profile)) {
    const std::string got = pin.got(c);
    if (got != pin.wanted)
      throw ConfigError(
          fmt::format("{}: {} = {}: contradicts profile = \"{}\", which fixes it to {} (remove the "
                      "profile line to run a combination of your own)",
                      shown_source, pin.key, got, c.profile, pin.wanted));
  }
}

}  // namespace bikesim::config
