#pragma once
// VirtualRig: the simulated physical rig (PhysicalRig) and a simulated rider behind the hal::Rig interface,
// in-process and in virtual time (docs/design.md §2). Deterministic for a given VirtualRigConfig::seed.
//
// Timing: read() returns the sensors sampled at the current virtual time; command() sets the drive's velocity
// reference; end_cycle(period) evaluates the rider once (torque held for the period) and advances the physics
// by `period` in sub-steps. present(view) stores what the rider sees for the next end_cycle(). Drive
// behaviour as a CiA 402 drive, with the per-cycle semantics of hal::Rig: request_enable() is carried out at
// the next read() (the emulated drive answers within one cycle); request_disable() brakes to zero (quick
// stop) and then disables; a disabled drive applies no torque (the shaft is free); commands are ignored
// unless enabled. An injected drive fault also quick-stops, reports kDriveFault and makes request_enable()
// fail until the injection is cleared.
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
  std::uint32_t drive_fault_code =
      0x5000;                // reported in RigMeasurement::fault_code (CiA 301 EMCY: device hardware)
  bool fail_start = false;   // start() returns false
  bool fail_enable = false;  // request_enable() ends in kFault (kInjectedEnableFailure)
};

// RigMeasurement::fault_code when no drive fault is active but the steer is beyond the mechanical end-stop
// (backend-specific code, manufacturer-specific EMCY range of CiA 301).
inline constexpr std::uint32_t kFaultCodeEndStop = 0xFF01;

class VirtualRig final : public hal::Rig {
 public:
  // `rider` null = hands off. The config is not validated here: call config::check_virtual_rig()
  // (bikesim/config/rig_checks.hpp) first; start() refuses an invalid config.
  explicit VirtualRig(const VirtualRigConfig& cfg, std::unique_ptr<Rider> rider = nullptr);

  // Validates the config and resets the simulation to its initial state (clock at start_time_ns, noise
  // reseeded, rider reset, drive disabled); call set_steer_state() after it.
  bool start() override;
  void stop() override;
  [[nodiscard]] std::string error() const override { return error_; }
  [[nodiscard]] std::string describe(const hal::RigFault& fault) const override;

  hal::RigMeasurement read() override;
  void command(double steer_rate_radps) override;
  void command_torque(double motor_torque_Nm) override;
  [[nodiscard]] bool torque_mode() const override { return cfg_.drive.torque_mode; }
  void end_cycle(std::uint64_t period_ns) override;
  void request_enable() override;
  void request_disable(bool fault) override;
  void present(const VirtualView& view) override;

  [[nodiscard]] hal::RigStatus status() const override { return status_; }
  [[nodiscard]] hal::RigFault fault() const override { return fault_; }

  // --- not part of hal::Rig (tests, tools) ---
  // request_enable() and the read() that carries it out (tools and tests that run no Controller); true if
  // enabled.
  bool enable_now() {
    request_enable();
    (void)read();
    return status_ == hal::RigStatus::kEnabled;
  }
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
  void step_drive_state();
  void latch(const hal::RigFault& fault);

  VirtualRigConfig cfg_;
  PhysicalRig physics_;
  std::unique_ptr<Rider> rider_;
  FaultInjection faults_{};
  VirtualView view_{};
  hal::RigStatus status_ = hal::RigStatus::kDisabled;
  hal::RigFault fault_{};
  bool started_ = false;
  hal::RigMeasurement last_{};
  std::uint64_t end_stop_cycles_ = 0;
  std::string error_;  // lifecycle only (start)
};

}  // namespace bikesim::sim
