#pragma once
// What one cycle of the Controller needs to know, and nothing more: the model, the haptic law and its gains,
// how the run starts and the limits the cycle checks. Plain data, so that bikesim_loop depends neither on the
// configuration file's reader nor on a rig backend; loop::controller_config() (bikesim/loop/from_config.hpp)
// fills it from a config::Config for bikesimd, `bikesim simulate`, the tests and the benches.
#include <array>

#include "bikesim/core/bicycle_parameters.hpp"
#include "bikesim/core/simulator_step.hpp"

namespace bikesim::loop {

struct ControllerConfig {
  core::BicycleParameters parameters = core::BicycleParameters::benchmark();
  core::SimulatorConfig simulator{};  // dt_s, the haptic law and its gains, the motor clamp

  struct Run {
    double speed_mps = 0.0;                     // virtual forward speed at start
    bool speed_measured = false;                // the speed comes from the rear-wheel encoder, not speed_mps
    std::array<double, 4> initial_state_deg{};  // x0 = [phi, delta, phidot, deltadot] in deg and deg/s
    bool autostart = false;                     // READY -> RUNNING as soon as the rig is enabled
    bool start_from_measured_steer = false;  // x0's steer = the handlebars' angle at the first fresh reading
    bool enable_drive = false;               // false: the drive stays disabled (bars free, model idle)
  } run;

  struct Limits {
    double steer_angle_max_deg = 0.0;  // end-stop: |delta| beyond -> FAULT
    double fall_roll_deg = 0.0;        // |phi| beyond -> FALLEN
    int stale_cycles_max = 0;          // consecutive cycles without fresh rig data -> FAULT
    double homing_rate_deg_s =
        0.0;  // reset / clear_fault move the handlebars to x0's steer at most this fast
  } limits;
};

}  // namespace bikesim::loop
