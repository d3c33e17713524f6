#include "bikesim/can/drive_scaling.hpp"

#include <cmath>

#include "bikesim/can/can_rig_config.hpp"
#include "bikesim/core/units.hpp"

namespace bikesim::can {
namespace {
using core::kTwoPi;
}  // namespace

DriveScaling DriveScaling::from(const CanRigConfig& c) {
  DriveScaling s;
  s.steer_encoder_counts_per_rev = c.steer_encoder_counts_per_rev;
  s.velocity_units_per_count_per_s = c.velocity_units_per_count_per_s;
  s.rated_torque_Nm = c.rated_torque_Nm;
  s.torque_actual_units_per_rated = c.torque_actual_units_per_rated;
  s.steer_angle_zero_counts = c.steer_angle_zero_counts;
  return s;
}

std::int32_t DriveScaling::velocity_units_from_radps(double radps) const {
  if (!std::isfinite(radps)) return 0;
  const double r = std::round(radps / kTwoPi * steer_encoder_counts_per_rev * velocity_units_per_count_per_s);
  if (r > 2147483647.0) return 2147483647;
  if (r < -2147483648.0) return -2147483647 - 1;
  return static_cast<std::int32_t>(r);
}

double DriveScaling::radps_from_velocity_units(std::int64_t units) const {
  return static_cast<double>(units) / velocity_units_per_count_per_s / steer_encoder_counts_per_rev * kTwoPi;
}

std::int16_t DriveScaling::torque_units_from_Nm(double torque_Nm) const {
  if (!std::isfinite(torque_Nm)) return 0;
  const double r = std::round(torque_Nm / rated_torque_Nm * torque_actual_units_per_rated);
  return static_cast<std::int16_t>(r > 32767.0 ? 32767.0 : (r < -32768.0 ? -32768.0 : r));
}

double DriveScaling::torque_Nm_from_units(std::int64_t units) const {
  return static_cast<double>(units) / torque_actual_units_per_rated * rated_torque_Nm;
}

double DriveScaling::rad_from_position_counts(std::int64_t counts) const {
  return static_cast<double>(counts - steer_angle_zero_counts) / steer_encoder_counts_per_rev * kTwoPi;
}

SteerTorqueScaling SteerTorqueScaling::from(const CanRigConfig& c) {
  return {c.steer_torque_Nm_per_count, c.steer_torque_zero_counts};
}

std::int16_t SteerTorqueScaling::counts_from_Nm(double torque_Nm) const {
  const double counts = std::round(torque_Nm / Nm_per_count) + static_cast<double>(zero_counts);
  if (!std::isfinite(counts)) return 0;
  return static_cast<std::int16_t>(counts > 32767.0 ? 32767.0 : (counts < -32768.0 ? -32768.0 : counts));
}

}  // namespace bikesim::can
