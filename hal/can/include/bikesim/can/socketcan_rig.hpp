#pragma once
// SocketCanRig: the CAN backend with the SocketCAN bus and the clock it runs on, owned together, so that
// bikesimd and bikesim-can-master build it alike (docs/design.md §6). It forwards the Rig calls to its
// CanRig.
#include <cstdint>
#include <optional>
#include <string>

#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/can_rig_config.hpp"
#include "bikesim/can/clock.hpp"
#include "bikesim/can/socketcan_bus.hpp"
#include "bikesim/can/socketcan_error.hpp"

namespace bikesim::can {

// Thrown by SocketCanRig's constructor: the set-up step that failed, with the bus's own error.
class SocketCanRigError : public SocketCanSetupError {
 public:
  enum class Step : std::uint8_t { kOpen, kReceiveFilters };
  SocketCanRigError(Step step, const SocketCanSetupError& cause) : SocketCanSetupError(cause), step_(step) {}
  [[nodiscard]] Step step() const noexcept { return step_; }

 private:
  Step step_;
};

class SocketCanRig : public hal::Rig {
 public:
  // Opens cfg.interface and sets the kernel receive filters to the rig's ids; throws SocketCanRigError.
  explicit SocketCanRig(const CanRigConfig& cfg);
  // Every exit path: quick stop, then wait until the drive confirms "disable voltage" (or its timeout).
  ~SocketCanRig() override;
  SocketCanRig(const SocketCanRig&) = delete;
  SocketCanRig& operator=(const SocketCanRig&) = delete;

  bool start() override { return rig_->start(); }
  void stop() override { rig_->stop(); }
  [[nodiscard]] std::string error() const override { return rig_->error(); }
  [[nodiscard]] std::string describe(const hal::RigFault& f) const override { return rig_->describe(f); }
  hal::RigMeasurement read() override { return rig_->read(); }
  void command(double steer_rate_radps) override { rig_->command(steer_rate_radps); }
  void command_torque(double torque_Nm) override { rig_->command_torque(torque_Nm); }
  [[nodiscard]] bool torque_mode() const override { return rig_->torque_mode(); }
  void end_cycle(std::uint64_t period_ns) override { rig_->end_cycle(period_ns); }
  void request_enable() override { rig_->request_enable(); }
  void request_disable(bool fault) override { rig_->request_disable(fault); }
  void present(const VirtualView& view) override { rig_->present(view); }
  [[nodiscard]] hal::RigStatus status() const override { return rig_->status(); }
  [[nodiscard]] hal::RigFault fault() const override { return rig_->fault(); }

  // The master itself, its bus and clock (diagnostics, bus load, the blocking calls of tools).
  [[nodiscard]] CanRig& can_rig() { return *rig_; }
  [[nodiscard]] const CanRig& can_rig() const { return *rig_; }
  [[nodiscard]] const SocketCanBus& bus() const { return bus_; }
  [[nodiscard]] Clock& clock() { return clock_; }

 private:
  SocketCanBus bus_;
  MonotonicClock clock_;
  std::optional<CanRig> rig_;  // built once the bus is open (it holds references to bus_ and clock_)
};

}  // namespace bikesim::can
