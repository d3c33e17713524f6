#pragma once
// The servo drive in velocity mode: first-order low-pass on the velocity command, PI on the velocity error
// (feedback: motor-side rate), torque limit with anti-windup (conditional integration: the integrator holds
// while the output is saturated in the direction of the error; it is also clamped to the torque limit). In
// torque mode (CiA 402 cyclic synchronous torque) an enabled drive applies its torque target instead; a quick
// stop still brakes with the velocity loop. Modes: disabled (zero torque, the shaft is free), enabled, quick
// stop (command 0 without filter and with the full torque limit until |rate| < threshold for the hold time,
// or the timeout, then disabled), as a CiA 402 drive does on a quick stop. Gains and their derivation from
// the rig facts: DriveConfig (virtual_rig_config.hpp).
#include <algorithm>
#include <cmath>

#include "bikesim/core/units.hpp"
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

class DriveVelocityLoop {
 public:
  enum class Mode : std::uint8_t { kDisabled, kEnabled, kQuickStop };

  explicit DriveVelocityLoop(const DriveConfig& cfg);

  // Enables from any mode; the command filter starts at `current_rate_radps` (bumpless), the integrator at 0.
  void enable(double current_rate_radps);
  void disable();     // immediately: zero torque
  void quick_stop();  // brake to zero, then disable (no effect when disabled)

  // Velocity reference [rad/s], clamped to +-max_velocity_radps; used while enabled.
  void set_command(double rate_radps);

  // Torque mode (DriveConfig::torque_mode): the torque target [N m], clamped to the torque limit; used while
  // enabled.
  void set_torque_command(double torque_Nm);
  // Switches the mode (the CAN emulator's 0x6060); the target torque restarts at 0.
  void set_torque_mode(bool torque) {
    cfg_.torque_mode = torque;
    torque_command_Nm_ = 0.0;
  }

  // One sub-step: torque for the measured motor-side rate; advances filter, integrator and quick-stop timer
  // by h_s (inline: called 20 000 times per simulated second).
  double update(double measured_rate_radps, double h_s);

  [[nodiscard]] Mode mode() const { return mode_; }
  [[nodiscard]] bool enabled() const { return mode_ == Mode::kEnabled; }
  [[nodiscard]] double torque_Nm() const { return torque_; }
  [[nodiscard]] double command_radps() const { return command_; }
  [[nodiscard]] double filtered_command_radps() const { return filtered_; }
  [[nodiscard]] bool saturated() const { return saturated_; }
  [[nodiscard]] const DriveConfig& config() const { return cfg_; }

 private:
  DriveConfig cfg_;
  Mode mode_ = Mode::kDisabled;
  double command_ = 0.0;
  double filtered_ = 0.0;
  double integral_Nm_ = 0.0;
  double torque_ = 0.0;
  double torque_command_Nm_ = 0.0;
  bool saturated_ = false;
  double quick_stop_elapsed_s_ = 0.0;
  double quick_stop_still_s_ = 0.0;  // time |rate| has stayed below the threshold
  double alpha_h_ = -1.0;            // h for which alpha_ was computed
  double alpha_ = 1.0;
};

inline double DriveVelocityLoop::update(double measured_rate_radps, double h_s) {
  if (mode_ == Mode::kDisabled) {
    torque_ = 0.0;
    return torque_;
  }
  // Cyclic synchronous torque: the target, within the limit.
  if (mode_ == Mode::kEnabled && cfg_.torque_mode) {
    torque_ = torque_command_Nm_;
    saturated_ = false;
    return torque_;
  }
  if (mode_ == Mode::kQuickStop) {
    quick_stop_elapsed_s_ += h_s;
    quick_stop_still_s_ = std::abs(measured_rate_radps) < cfg_.quick_stop_rate_threshold_radps
                              ? quick_stop_still_s_ + h_s
                              : 0.0;
    if (quick_stop_still_s_ >= cfg_.quick_stop_hold_s || quick_stop_elapsed_s_ >= cfg_.quick_stop_timeout_s) {
      disable();
      return torque_;
    }
  } else if (cfg_.command_lowpass_hz > 0.0) {
    if (h_s != alpha_h_) {
      alpha_ = 1.0 - std::exp(-2.0 * core::kPi * cfg_.command_lowpass_hz * h_s);
      alpha_h_ = h_s;
    }
    filtered_ += alpha_ * (command_ - filtered_);
  } else {
    filtered_ = command_;
  }
  const double error = filtered_ - measured_rate_radps;
  const double limit = cfg_.torque_limit_Nm;
  const double unsaturated = cfg_.proportional_gain_Nm_per_radps * error + integral_Nm_;
  torque_ = std::clamp(unsaturated, -limit, limit);
  saturated_ = torque_ != unsaturated;
  // Conditional integration: hold the integrator while saturated in the direction the error pushes.
  if (!(saturated_ && unsaturated * error > 0.0)) {
    integral_Nm_ = std::clamp(integral_Nm_ + cfg_.integral_gain_Nm_per_rad * error * h_s, -limit, limit);
  }
  return torque_;
}

}  // namespace bikesim::sim
