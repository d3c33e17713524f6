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

}  // namespace bikesim::sim
