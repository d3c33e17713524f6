#pragma once
// The rig emulator (tools/bikesim-rig): the CiA 402 drive node and the sensor node of docs/design.md §6 on a
// CanBus, in front of the physical rig simulation of hal/sim (PhysicalRig + a rider model). Lock-step with
// the master: each SYNC applies the RPDO received before it, advances the plant by one cycle period and
// answers with the TPDOs. Without SYNCs for free_run_after_ms the plant advances on the caller's clock, so a
// drive that lost the master's heartbeat really brakes the motor to rest (quick stop) and reports it.
#include <cstdint>
#include <memory>
#include <vector>

#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/can_rig_config.hpp"
#include "bikesim/can/drive/cia402_device.hpp"
#include "bikesim/can/drive_scaling.hpp"
#include "bikesim/rig/emulated_node.hpp"
#include "bikesim/rig/fault_script.hpp"
#include "bikesim/sim/physical_rig.hpp"
#include "bikesim/sim/rider.hpp"
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::rig {

struct RigEmulatorConfig {
  can::CanRigConfig can{};  // node ids, scale factors, cycle period: the same [can] section as the daemon
  sim::VirtualRigConfig plant{};  // the physical rig (hal/sim)
  bool supports_csv = true;       // 0x6502 bit 8; false: PV only (exercises the master's fallback)
  bool supports_pv = true;        // 0x6502 bit 2
  bool supports_cst = true;       // 0x6502 bit 9: cyclic synchronous torque (mode 10)
  bool supports_tq = true;        // 0x6502 bit 3: profile torque (mode 4)
  double free_run_after_ms =
      20.0;  // > 0; no SYNC for this long (at least 5 periods) -> the plant runs on the wall clock
};

class RigEmulator;

class DriveNode final : public EmulatedNode {
 public:
  DriveNode(can::CanBus& bus, RigEmulator& rig, LogSink log);
  [[nodiscard]] const can::Cia402Device& device() const { return device_; }
  void inject_fault(std::uint16_t emcy_code, std::uint8_t error_register, std::uint64_t now_ns);
  // Plant side after each plant step: completes quick stop / fault reaction once the motor is at rest.
  void after_plant_step(std::uint64_t now_ns);
  [[nodiscard]] double target_velocity_radps() const;
  [[nodiscard]] double target_torque_Nm() const;  // 0x6071 (torque modes 10 and 4)

 protected:
  void on_reset_application() override;
  void before_tpdos(std::uint64_t now_ns) override;
  void after_rpdos(std::uint64_t now_ns) override;
  void on_heartbeat_lost(std::uint8_t producer, std::uint64_t now_ns) override;

 private:
  void apply_power();
  RigEmulator& rig_;
  can::DriveScaling scaling_;  // the master's conversions, the other way round
  can::Cia402Device device_;
  can::Cia402State logged_state_ = can::Cia402State::kSwitchOnDisabled;
};

class SensorNode final : public EmulatedNode {
 public:
  SensorNode(can::CanBus& bus, RigEmulator& rig, LogSink log);

 protected:
  void before_tpdos(std::uint64_t now_ns) override;

 private:
  RigEmulator& rig_;
  can::SteerTorqueScaling torque_scaling_;  // the master's conversion, the other way round
};

class RigEmulator {
 public:
  // `rider` null = hands off.
  RigEmulator(can::CanBus& bus, const RigEmulatorConfig& cfg, std::unique_ptr<sim::Rider> rider, LogSink log);

  // Both nodes power on (boot-up messages).
  void power_on(std::uint64_t now_ns);
  void add_faults(const std::vector<FaultEvent>& events);
  // Drains the bus and runs the timers (heartbeats, faults, free run). Call often (e.g. every 100 us).
  void poll(std::uint64_t now_ns);
  void on_frame(const can::CanFrame& f, std::uint64_t now_ns);

  [[nodiscard]] std::uint64_t syncs() const { return syncs_; }
  [[nodiscard]] double emulated_ms() const;  // SYNCs answered x cycle period
  [[nodiscard]] can::Cia402State drive_state() const { return drive_.device().state(); }
  [[nodiscard]] bool motor_powered() const {
    return plant_.drive().mode() != sim::DriveVelocityLoop::Mode::kDisabled;
  }
  [[nodiscard]] double motor_rate_radps() const { return plant_.sensors().drive_rate_radps; }
  [[nodiscard]] double motor_command_radps() const { return plant_.drive().command_radps(); }
  [[nodiscard]] std::uint64_t unexpected_frames() const { return unexpected_; }
  sim::PhysicalRig& plant() { return plant_; }
  [[nodiscard]] const sim::PhysicalRig& plant() const { return plant_; }
  DriveNode& drive() { return drive_; }
  SensorNode& sensor() { return sensor_; }
  [[nodiscard]] const RigEmulatorConfig& config() const { return cfg_; }
  void log(const std::string& s) const {
    if (log_) log_(s);
  }

 private:
  void on_sync(std::uint64_t now_ns);
  void step_plant(std::uint64_t period_ns, std::uint64_t now_ns);
  void run_faults(std::uint64_t now_ns);
  void start_fault(const FaultEvent& e, std::uint64_t now_ns);

  can::CanBus& bus_;
  RigEmulatorConfig cfg_;
  LogSink log_;
  sim::PhysicalRig plant_;
  std::unique_ptr<sim::Rider> rider_;
  DriveNode drive_;
  SensorNode sensor_;
  std::uint64_t syncs_ = 0;
  std::uint64_t last_sync_ns_ = 0;
  std::uint64_t last_free_run_ns_ = 0;
  bool free_running_ = false;
  bool motor_was_powered_ = false;
  std::uint64_t unexpected_ = 0;
  struct Scheduled {
    FaultEvent event;
    bool started = false;
    bool ended = false;
  };
  std::vector<Scheduled> faults_;
};

}  // namespace bikesim::rig
