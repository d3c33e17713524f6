#include "bikesim/loop/from_config.hpp"

namespace bikesim::loop {

ControllerConfig controller_config(const config::Config& cfg) {
  ControllerConfig c;
  c.parameters = cfg.parameters;
  c.simulator = cfg.simulator;
  c.run.speed_mps = cfg.run.speed_mps;
  c.run.speed_measured = cfg.run.speed_source == config::SpeedSource::kMeasured;
  c.run.initial_state_deg = cfg.run.initial_state_deg;
  c.run.autostart = cfg.run.autostart;
  c.run.start_from_measured_steer = cfg.run.start_from_measured_steer;
  c.run.enable_drive = cfg.run.enable_drive;
  c.limits.steer_angle_max_deg = cfg.safety.steer_angle_max_deg;
  c.limits.fall_roll_deg = cfg.safety.fall_roll_deg;
  c.limits.stale_cycles_max = cfg.safety.stale_cycles_max;
  c.limits.homing_rate_deg_s = cfg.safety.homing_rate_deg_s;
  return c;
}

RtSetupConfig rt_setup_config(const config::LoopConfig& loop) {
  return {.priority = loop.priority,
          .cpu = loop.cpu,
          .prefault_stack_kib = loop.prefault_stack_kib,
          .prefault_heap_mib = loop.prefault_heap_mib};
}

}  // namespace bikesim::loop
