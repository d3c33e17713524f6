#pragma once
// The [rig.can] section of the rig configuration (config/rig.toml), taken by hal/can: one field per TOML key,
// same names, units in the names, defaults from tests/reference/rig-facts.md and docs/design.md §6. The
// allowed ranges are the config schema's (config/src/schema_can_rig.cpp); check_can_rig() (rig_checks.hpp)
// makes the checks of several fields.
#include <cstddef>
#include <cstdint>
#include <string>

namespace bikesim::config {

struct CanRigConfig {
  // --- bus ---
  std::string interface = "can0";  // SocketCAN interface (vcan0 for the emulator)
  std::uint32_t bitrate_bps =
      1'000'000;  // used for the bus-load figure (the interface's bitrate is set by `ip link`)
  std::uint32_t cycle_period_us =
      1000;  // the period of RPDO + SYNC during start()/enable() (the loop's own period afterwards)

  // --- nodes ---
  std::uint8_t master_node_id = 127;  // the daemon's heartbeat COB-ID is 0x700 + this
  std::uint8_t drive_node_id = 1;     // distinct from the others
  std::uint8_t sensor_node_id = 2;    // distinct from the others

  // --- NMT / heartbeat / SDO timing ---
  std::uint32_t master_heartbeat_period_ms = 50;  // the daemon's heartbeat
  std::uint32_t drive_heartbeat_consumer_timeout_ms =
      200;  // written to the drive's 0x1016:01: the drive stops the motor if the daemon's heartbeat is
            // missing this long
  std::uint32_t node_heartbeat_period_ms = 50;    // written to 0x1017 of both nodes
  std::uint32_t node_heartbeat_timeout_ms = 200;  // the daemon's consumer of the nodes' heartbeats
  std::uint32_t sdo_timeout_ms = 100;             // per SDO server response
  std::uint32_t boot_timeout_ms =
      2000;  // boot-up after NMT reset communication, and first PDOs after NMT start
  std::uint32_t state_transition_timeout_ms = 500;  // each CiA 402 transition of enable()
  std::uint32_t disable_timeout_ms = 200;           // quick stop -> disable voltage at the latest after this
  std::uint32_t stale_cycles_to_fault = 10;  // consecutive cycles without fresh drive/sensor PDOs -> fault

  // --- drive (CiA 402) ---
  // kAuto: with a velocity law, CSV (9) if 0x6502 says so (or 0x6502 is absent), else PV (3); with a torque
  // law (kinematic-torque), CST (10) likewise, else profile torque (4). The others force one. Spelled
  // kDriveModeNames.
  enum class DriveMode : std::uint8_t { kAuto, kCsv, kPv, kCst, kTq };
  DriveMode drive_mode = DriveMode::kAuto;
  // Set by the config loader from [simulator] haptic_law (not a key): the drive runs a torque mode and
  // command values are motor torques (0x6071 target torque) instead of steer rates (0x60FF).
  bool torque_mode = false;
  // Counts of the drive's position actual 0x6064 per steer-shaft revolution (motor encoder counts/rev x gear
  // ratio; rig-facts.md: 152000 on the original rig's steer encoder).
  double steer_encoder_counts_per_rev = 152000.0;
  double velocity_units_per_count_per_s =
      1.0;                         // drive velocity unit (0x60FF/0x606C) per encoder count/s (1: counts/s)
  double rated_torque_Nm = 10.78;  // motor rated torque (rig-facts.md full scale)
  double torque_actual_units_per_rated = 1000.0;  // 0x6077 units per rated torque (CiA 402: per mille)
  std::int32_t steer_angle_zero_counts = 0;       // position actual at steer angle 0
  double max_steer_rate_radps =
      5.235987755982989;  // hard clamp of the command in the backend (300 deg/s, rig-facts.md)

  // --- sensor node ---
  bool configure_sensor_pdo =
      true;  // map the sensor node's TPDO1 by SDO at start() (false: the node comes pre-configured)
  std::uint16_t sensor_torque_index =
      0x6401;  // object of the steer torque (int16), CiA 401 "read analogue input 16-bit"
  std::uint8_t sensor_torque_sub = 1;
  std::uint16_t sensor_wheel_count_index =
      0x2010;  // object of the rear-wheel count (int32), manufacturer specific
  std::uint8_t sensor_wheel_count_sub = 0;
  double steer_torque_Nm_per_count =
      43.0 / 2048.0;  // T = (counts - zero) * this (rig-facts.md: 43 N m per half range of 2048)
  std::int32_t steer_torque_zero_counts = 0;  // counts at zero torque (the node sends signed counts)
  std::int32_t steer_torque_max_abs_counts =
      2047;                                   // |counts - zero| >= this -> kSensorOutOfRange (ADC saturation)
  double rear_wheel_counts_per_rev = 1152.0;  // rig-facts.md: 48 lines x 4 edges x 6 roller ratio
  double rear_wheel_radius_m = 0.3;           // v = r * wheel rate (benchmark bicycle rR)
  std::uint32_t speed_window_cycles = 32;   // FOAW window of the speed estimate in samples (rig-facts.md: 32)
  double speed_foaw_error_counts = 3.0;     // FOAW error bound in counts (rig-facts.md: 3)
  bool speed_foaw_best_fit = false;         // key speed_foaw_fit: "end" (false) | "best" (the firmware's)
  std::uint32_t speed_average_samples = 1;  // moving average after the FOAW (1: none; firmware: 5)
};

}  // namespace bikesim::config
