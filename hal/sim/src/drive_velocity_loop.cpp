#include "bikesim/sim/drive_velocity_loop.hpp"

#include <algorithm>
#include <cmath>

namespace bikesim::sim {

DriveVelocityLoop::DriveVelocityLoop(const DriveConfig& cfg) : cfg_(cfg) {}

void DriveVelocityLoop::enable(double current_rate_radps) {
  mode_ = Mode::kEnabled;
  command_ = torque_command_Nm_ = 0.0;
  filtered_ = std::clamp(current_rate_radps, -cfg_.max_velocity_radps, cfg_.max_velocity_radps);
  integral_Nm_ = 0.0;
  torque_ = 0.0;
  saturated_ = false;
}

void DriveVelocityLoop::disable() {
  mode_ = Mode::kDisabled;
  command_ = filtered_ = integral_Nm_ = torque_ = torque_command_Nm_ = 0.0;
  saturated_ = false;
}

void DriveVelocityLoop::quick_stop() {
  if (mode_ == Mode::kDisabled) return;
  if (mode_ != Mode::kQuickStop) quick_stop_elapsed_s_ = quick_stop_still_s_ = 0.0;
  mode_ = Mode::kQuickStop;
  command_ = filtered_ = 0.0;
}

void DriveVelocityLoop::set_command(double rate_radps) {
  if (mode_ != Mode::kEnabled) return;
  // NaN would poison the filter: treat it as 0 (a drive receives an integer on the bus; it cannot be NaN).
  if (!std::isfinite(rate_radps)) rate_radps = 0.0;
  command_ = std::clamp(rate_radps, -cfg_.max_velocity_radps, cfg_.max_velocity_radps);
}

void DriveVelocityLoop::set_torque_command(double torque_Nm) {
  if (mode_ != Mode::kEnabled || !cfg_.torque_mode) return;
  if (!std::isfinite(torque_Nm)) torque_Nm = 0.0;
  torque_command_Nm_ = std::clamp(torque_Nm, -cfg_.torque_limit_Nm, cfg_.torque_limit_Nm);
}

double DriveVelocityLoop::update(double measured_rate_radps, double h_s) {
  if (mode_ == Mode::kDisabled) {
    torque_ = 0.0;
    return torque_;
  }
  if (mode_ == Mode::kEnabled && cfg_.torque_mode) {  // cyclic synchronous torque: the target, within the limit
    torque_ = torque_command_Nm_;
    saturated_ = false;
    return torque_;
  }
  if (mode_ == Mode::kQuickStop) {
    quick_stop_elapsed_s_ += h_s;
    quick_stop_still_s_ = std::abs(measured_rate_radps) < cfg_.quick_stop_rate_threshold_radps ? quick_stop_still_s_ + h_s : 0.0;
    if (quick_stop_still_s_ >= cfg_.quick_stop_hold_s || quick_stop_elapsed_s_ >= cfg_.quick_stop_timeout_s) {
      disable();
      return torque_;
    }
  } else if (cfg_.command_lowpass_hz > 0.0) {
    if (h_s != alpha_h_) {
      alpha_ = 1.0 - std::exp(-2.0 * kPi * cfg_.command_lowpass_hz * h_s);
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
