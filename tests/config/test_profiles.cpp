#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/core/units.hpp"
#include "config_test_support.hpp"

using bikesim::config::Config;
using bikesim::config::ConfigError;
using bikesim::config::load_config;
using bikesim::config::parse_config;
using bikesim::config::testing::contains;
using bikesim::config::testing::error_of;

namespace {

constexpr double kDeg = bikesim::core::kRadPerDeg;
const std::string kProfiles = std::string(BIKESIM_SOURCE_DIR) + "/config/profiles/";

std::string error_of_file(const std::string& path) {
  try {
    (void)load_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  FAIL("accepted: " << path);
  return {};
}

// A config file and its drop-in folder under /tmp, removed at the end.
struct TempConfig {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("bikesim-dropin-" + std::to_string(getpid()));
  std::filesystem::path file = dir / "rig.toml";
  TempConfig(const std::string& main_text) {
    std::filesystem::create_directories(dir / "rig.toml.d");
    std::ofstream(file) << main_text;
  }
  void drop_in(const std::string& name, const std::string& text) const {
    std::ofstream(dir / "rig.toml.d" / name) << text;
  }
  ~TempConfig() { std::filesystem::remove_all(dir); }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("profile icsc2017: the March 2017 firmware (rig-facts.md), complete and loadable") {
  const Config c = load_config(kProfiles + "icsc2017.toml");
  CHECK(c.profile == "icsc2017");
  CHECK(c.simulator.haptic_law == bikesim::core::HapticLaw::kEq3);
  CHECK(c.simulator.upper_assembly_inertia_kgm2 == 0.1314);
  CHECK(c.simulator.noise.q == 1.0);
  CHECK(c.simulator.noise.r == 0.001);
  CHECK(c.simulator.max_steer_rate_radps == doctest::Approx(100.0 * kDeg));
  CHECK(c.parameters.g == 9.80665);
  CHECK(c.simulator.speed_quantum_mps == 0.1);
  CHECK(c.virtual_rig.rear_wheel.foaw_best_fit);
  CHECK(c.virtual_rig.rear_wheel.average_samples == 5);
  CHECK(c.can_rig.speed_foaw_best_fit);
  CHECK(c.can_rig.speed_average_samples == 5);
  CHECK(c.run.initial_state_deg[0] == 22.72302);
}

TEST_CASE("profile phobos-2017-09: the torque-ratio law, q = 10, r = 1, +-300 deg/s") {
  const Config c = load_config(kProfiles + "phobos-2017-09.toml");
  CHECK(c.profile == "phobos-2017-09");
  CHECK(c.simulator.haptic_law == bikesim::core::HapticLaw::kTorqueRatio);
  CHECK(c.simulator.full_assembly_inertia_kgm2 / c.simulator.upper_assembly_inertia_kgm2 ==
        doctest::Approx(0.0828 / 0.0413));
  CHECK(c.simulator.noise.q == 10.0);
  CHECK(c.simulator.noise.r == 1.0);
  CHECK(c.simulator.max_steer_rate_radps == doctest::Approx(300.0 * kDeg));
  CHECK(c.run.start_from_measured_steer);
}

TEST_CASE("rig.toml: eq. 3 with the paper-era noise, starting from the measured steer") {
  const Config c = load_config(std::string(BIKESIM_SOURCE_DIR) + "/config/rig.toml");
  CHECK(c.profile.empty());
  CHECK(c.simulator.haptic_law == bikesim::core::HapticLaw::kEq3);
  CHECK(c.simulator.noise.q == 1.0);
  CHECK(c.simulator.noise.r == 0.001);
  CHECK(c.run.start_from_measured_steer);
}

TEST_CASE("a profile with a contradicting key is refused, naming the key, the value and the profile") {
  std::string text = read_text(kProfiles + "icsc2017.toml");
  const auto at = text.find("kalman_q = 1.0");
  REQUIRE(at != std::string::npos);
  text.replace(at, 14, "kalman_q = 10.0");
  const std::string e = error_of(text);
  CHECK(contains(e, "simulator.kalman_q = 10"));
  CHECK(contains(e, "profile = \"icsc2017\""));
  // An unknown profile name is refused too.
  CHECK(contains(error_of("profile = \"phobos-2018\"\n"), "must be one of"));
}

TEST_CASE(
    "drop-ins: FILE.d/*.toml in name order replace values, a contradiction of the profile names the "
    "drop-in") {
  TempConfig t("[run]\nspeed_mps = 4.0\n[simulator]\nkalman_q = 2.0\n");
  t.drop_in("20-speed.toml", "[run]\nspeed_mps = 4.5\n");
  t.drop_in("10-speed.toml", "[run]\nspeed_mps = 3.0\nautostart = false\n");
  t.drop_in("notes.txt", "not toml, ignored");
  const Config c = load_config(t.file.string());
  CHECK(c.run.speed_mps == 4.5);      // 20- after 10-
  CHECK_FALSE(c.run.autostart);       // tables merge key by key
  CHECK(c.simulator.noise.q == 2.0);  // untouched keys stay
  REQUIRE(c.drop_ins.size() == 2);
  CHECK(contains(c.drop_ins[0], "10-speed.toml"));

  TempConfig p(read_text(kProfiles + "phobos-2017-09.toml"));
  p.drop_in("50-noise.toml", "[simulator]\nkalman_r = 0.001\n");
  const std::string e = error_of_file(p.file.string());
  CHECK(contains(e, "simulator.kalman_r = 0.001"));
  CHECK(contains(e, "50-noise.toml"));
  CHECK(contains(e, "phobos-2017-09"));
}

TEST_CASE("haptic law and drive mode: a law the configured drive mode cannot serve is refused") {
  CHECK(
      contains(error_of("[simulator]\nhaptic_law = \"kinematic-torque\"\n[rig.can]\ndrive_mode = \"csv\"\n"),
               "needs a torque mode"));
  CHECK(contains(error_of("[simulator]\nhaptic_law = \"eq3\"\n[rig.can]\ndrive_mode = \"cst\"\n"),
                 "needs a velocity mode"));
  CHECK(contains(error_of("[simulator]\nhaptic_law = \"spring\"\n"), "simulator.haptic_law"));
  const Config k =
      parse_config("[simulator]\nhaptic_law = \"kinematic-torque\"\n[rig.can]\ndrive_mode = \"tq\"\n", "k");
  CHECK(k.can_rig.torque_mode);
  CHECK(k.virtual_rig.drive.torque_mode);
  const Config v = parse_config("[simulator]\nhaptic_law = \"zero-input\"\n", "v");
  CHECK_FALSE(v.can_rig.torque_mode);
}

TEST_CASE("speed estimation keys and the sensor sign are read and checked") {
  const Config c = parse_config(
      "[rig.virtual.rear_wheel]\nfoaw_fit = \"best\"\naverage_samples = 5\n[rig.virtual.torque_sensor]\nsign "
      "= -1\n"
      "[simulator]\nspeed_quantum_mps = 0.1\n",
      "s");
  CHECK(c.virtual_rig.rear_wheel.foaw_best_fit);
  CHECK(c.virtual_rig.torque_sensor.sign == -1);
  CHECK(c.simulator.speed_quantum_mps == 0.1);
  CHECK(contains(error_of("[rig.virtual.torque_sensor]\nsign = 0\n"), "rig.virtual.torque_sensor.sign = 0"));
  CHECK(contains(error_of("[rig.can]\nspeed_foaw_fit = \"middle\"\n"), "rig.can.speed_foaw_fit"));
  CHECK(contains(error_of("[rig.can]\nspeed_average_samples = 17\n"), "rig.can.speed_average_samples = 17"));
}

TEST_CASE(
    "every shipped config keeps the ring and the socket in the runtime directory, not world-writable "
    "/dev/shm") {
  // docs/design.md §13: in a world-writable directory anyone can squat the ring's name before bikesimd
  // starts.
  const std::string root = std::string(BIKESIM_SOURCE_DIR) + "/config/";
  for (const std::string file :
       {"virtual.toml", "rig.toml", "profiles/icsc2017.toml", "profiles/phobos-2017-09.toml"}) {
    CAPTURE(file);
    const Config c = load_config(root + file);
    CHECK(c.ipc.ring_path == "/run/bikesim/state");
    CHECK(c.ipc.control_socket == "/run/bikesim/control.sock");
    CHECK(c.ipc.group == "bikesim");
  }
}
