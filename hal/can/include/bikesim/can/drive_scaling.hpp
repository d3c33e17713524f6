#pragma once
// The CiA 402 unit conversions of the drive (docs/design.md §6): one definition for both ends of the bus, the
// master (CanRig) and the drive emulator (tools/bikesim-rig). Position actual 0x6064 is in encoder counts
// (steer_encoder_counts_per_rev per steer revolution, steer_angle_zero_counts at angle 0); velocity
// 0x60FF/0x606C in velocity units (velocity_units_per_count_per_s per encoder count/s); torque 0x6071/0x6077
// in torque_actual_units_per_rated per rated torque (CiA 402: per mille). Pure arithmetic: RT-safe.
#include <cstdint>

namespace bikesim::config {
struct CanRigConfig;
}  // namespace bikesim::config

namespace bikesim::can {

using config::CanRigConfig;

struct DriveScaling {
  double steer_encoder_counts_per_rev = 152000.0;  // > 0
  double velocity_units_per_count_per_s = 1.0;     // > 0
  double rated_torque_Nm = 10.78;                  // > 0
  double torque_actual_units_per_rated = 1000.0;   // > 0
  std::int32_t steer_angle_zero_counts = 0;

  // The scale factors of the [rig.can] section (the schema's ranges keep them > 0; CanRig::start() checks
  // again).
  static DriveScaling from(const CanRigConfig& c);

  // 0x60FF / 0x606C: rounded to the nearest unit, saturated to int32; a non-finite rate gives 0.
  [[nodiscard]] std::int32_t velocity_units_from_radps(double radps) const;
  [[nodiscard]] double radps_from_velocity_units(std::int64_t units) const;
  // 0x6071 / 0x6077: rounded, saturated to int16 (their width); a non-finite torque gives 0. No limit at the
  // rated torque here: the master clamps its command to it first, while the drive reports what it measures.
  [[nodiscard]] std::int16_t torque_units_from_Nm(double torque_Nm) const;
  [[nodiscard]] double torque_Nm_from_units(std::int64_t units) const;
  // 0x6064: the steer angle of a position actual, and the position actual of an encoder count from angle 0.
  [[nodiscard]] double rad_from_position_counts(std::int64_t counts) const;
  [[nodiscard]] std::int64_t position_counts_from_encoder_counts(std::int64_t encoder_counts) const {
    return encoder_counts + steer_angle_zero_counts;
  }
};

// The sensor node's steer torque (TPDO1): signed counts about a zero, T = (counts - zero) * Nm_per_count
// (rig-facts.md: 43 N m per half range of 2048). One definition for the master (CanRig) and the emulator's
// sensor node.
struct SteerTorqueScaling {
  double Nm_per_count = 43.0 / 2048.0;  // != 0
  std::int32_t zero_counts = 0;

  // steer_torque_Nm_per_count and steer_torque_zero_counts of [rig.can].
  static SteerTorqueScaling from(const CanRigConfig& c);

  [[nodiscard]] double Nm_from_counts(std::int64_t counts) const {
    return static_cast<double>(counts - zero_counts) * Nm_per_count;
  }
  // Rounded to the nearest count, saturated to int16 (the TPDO's width); a non-finite torque gives 0.
  [[nodiscard]] std::int16_t counts_from_Nm(double torque_Nm) const;
};

}  // namespace bikesim::can
