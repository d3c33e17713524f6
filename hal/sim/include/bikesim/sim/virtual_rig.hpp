#pragma once
// VirtualRig: the simulated physical rig (PhysicalRig) and a simulated rider behind the hal::Rig interface, in-process
// and in virtual time (docs/design.md §2). Deterministic for a given VirtualRigConfig::seed.
//
// Timing: read() returns the sensors sampled at the current virtual time; command() sets the drive's velocity
// reference; end_cycle(period) evaluates the rider once (torque held for the period) and advances the physics by
// `period` in sub-steps. present(view) stores what the rider sees for the next end_cycle().
// Drive behaviour as a CiA 402 drive: disable() and fault() brake to zero (quick stop) and then disable; a disabled
// drive applies no torque (the shaft is free); commands are ignored unless enabled. An injected drive fault also
// quick-stops, reports kDriveFault and refuses enable() until the injection is cleared.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "bikesim/hal/rig.hpp"
#include "bikesim/sim/physical_rig.hpp"
#include "bikesim/sim/rider.hpp"
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

// Test hooks (not RT-critical, but allocation-free).
struct FaultInjection {
  bool steer_encoder_stale = false;  // read() repeats the last steer angle and flags kSteerAngleStale
  bool torque_sensor_stale = false;  // ... the last torque, kSteerTorqueStale
  bool speed_stale = false;          // ... the last speed / wheel angle, kSpeedStale
  bool drive_fault = false;          // the drive faults: quick stop, disable, kDriveFault, status kFault
  std::uint32_t drive_fault_code = 0x5000;  // reported in RigMeasurement::fault_code (CiA 301 EMCY: device hardware)
  bool fail_start = false;           // start() returns false
  bool fail_enable = false;          // enable() returns false
};

// RigMeasurement::fault_code when no drive fault is active but the steer is beyond the mechanical end-stop
// (backend-specific code, manufacturer-specific EMCY range of CiA 301).
inline constexpr std::uint32_t kFaultCodeEndStop = 0xFF01;

class VirtualRig final : public hal::Rig {
 public:
  // `rider` null = hands off. The config is not validated here: call validate() (config_validation.hpp) first;
  // start() refuses an invalid config.
  explicit VirtualRig(const VirtualRigConfig& cfg, std::unique_ptr<Rider> rider = nullptr);

  // Validates the config and resets the simulation to its initial state (clock at start_time_ns, noise reseeded,
  // rider reset, drive disabled); call set_steer_state() after it.
  bool start() override;
  bool enable() override;
  void disable() override;
  void fault() override;

  hal::RigMeasurement read() override;
  void command(double steer_rate_radps) override;
  void command_torque(double motor_torque_Nm) override;
  [[nodiscard]] bool torque_mode() const override { return cfg_.drive.torque_mode; }
  void end_cycle(std::uint64_t period_ns) override;
  void present(const VirtualView& view) override;

  [[nodiscard]] hal::RigStatus status() const override;
  [[nodiscard]] const char* error() const override;

  // --- not part of hal::Rig (tests, tools) ---
  void inject(const FaultInjection& faults);
  [[nodiscard]] const FaultInjection& injected() const { return faults_; }
  // Puts the handlebar at an angle and rate (e.g. the model's x0), not RT.
  void set_steer_state(double angle_rad, double rate_radps);
  [[nodiscard]] bool beyond_end_stop() const { return physics_.truth().beyond_end_stop; }
  // Cycles that ended with the steer beyond the end-stop.
  [[nodiscard]] std::uint64_t end_stop_cycles() const { return end_stop_cycles_; }
  [[nodiscard]] double last_rider_torque_Nm() const { return physics_.truth().rider_torque_Nm; }
  [[nodiscard]] const PhysicalRig& physics() const { return physics_; }
  [[nodiscard]] const VirtualRigConfig& config() const { return cfg_; }
  [[nodiscard]] const Rider& rider() const { return *rider_; }

 private:
  void set_error(const char* what);

  VirtualRigConfig cfg_;
  PhysicalRig physics_;
  std::unique_ptr<Rider> rider_;
  FaultInjection faults_{};
  VirtualView view_{};
  hal::RigStatus status_ = hal::RigStatus::kDisabled;
  bool started_ = false;
  bool loop_fault_ = false;
  hal::RigMeasurement last_{};
  std::uint64_t end_stop_cycles_ = 0;
  std::string error_;  // set only outside the RT path (start/enable) or from fixed literals
  const char* error_literal_ = "";
};

}  // namespace bikesim::sim
