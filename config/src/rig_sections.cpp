#include "bikesim/config/rig_sections.hpp"

#include <fmt/format.h>

#include "bikesim/config/config.hpp"
#include "bikesim/config/rig_checks.hpp"
#include "bikesim/config/schema.hpp"
#include "bikesim/core/units.hpp"

using bikesim::core::kRadPerDeg;

namespace bikesim::config {

namespace {

void read_torque_sensor(TableReader t, Config& c) {
  read_keys(t, keys_of("rig.virtual.torque_sensor"), c);
  if (c.virtual_rig.torque_sensor.sign == 0)
    t.fail("sign", "0", "must be 1 (eq. 2's sign) or -1 (an inverted sensor)");
  t.finish();
}

void read_rider(TableReader r, Config& c) {
  read_keys(r, keys_of("rig.virtual.rider"), c);
  const auto& rc = c.virtual_rig.rider;
  if (rc.kind == RiderConfig::Kind::kTorqueScript && rc.torque_script_path.empty())
    r.fail("torque_script_path", "\"\"", "a torque-script rider needs a CSV file (columns t_s and T_Nm)");
  r.finish();
}

void read_can(TableReader t, Config& c) {
  read_keys(t, keys_of("rig.can"), c);
  try {
    check_can_rig(c.can_rig);
  } catch (const ConfigError& e) {
    t.fail("", "this section", e.what());
  }
  t.finish();
}

}  // namespace

void follow_initial_state(Config& c) {
  c.virtual_rig.steering.initial_steer_rad = c.run.initial_state_deg[1] * kRadPerDeg;
  c.virtual_rig.steering.initial_steer_rate_radps = c.run.initial_state_deg[3] * kRadPerDeg;
}

void read_rig_sections(TableReader& rig, Config& c) {
  auto& v = c.virtual_rig;
  // The haptic law decides the drive's mode for every backend (velocity, or torque for kinematic-torque).
  v.drive.torque_mode = c.can_rig.torque_mode = core::needs_torque_mode(c.simulator.haptic_law);
  TableReader vr = rig.sub("virtual");
  read_keys(vr, keys_of("rig.virtual"), c);
  read_table(vr.sub("steering"), "rig.virtual.steering", c);
  read_table(vr.sub("drive"), "rig.virtual.drive", c);
  read_torque_sensor(vr.sub("torque_sensor"), c);
  read_table(vr.sub("steer_encoder"), "rig.virtual.steer_encoder", c);
  read_table(vr.sub("rear_wheel"), "rig.virtual.rear_wheel", c);
  read_table(vr.sub("speed_profile"), "rig.virtual.speed_profile", c);
  read_rider(vr.sub("rider"), c);
  follow_initial_state(c);
  try {
    check_virtual_rig(v);
  } catch (const ConfigError& e) {
    vr.fail("", "this section", e.what());
  }
  vr.finish();

  read_can(rig.sub("can"), c);
}

}  // namespace bikesim::config
