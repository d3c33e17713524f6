#include "bikesim/daemon/rig_factory.hpp"

#include <spdlog/spdlog.h>

#include <optional>
#include <stdexcept>

#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/clock.hpp"
#include "bikesim/can/socketcan_bus.hpp"

namespace bikesim::daemon {

namespace {

// The CAN backend with the bus and clock it runs on, owned together.
class SocketCanRig final : public hal::Rig {
 public:
  SocketCanRig(const can::CanRigConfig& cfg, double period_s) : cfg_bitrate_(cfg.bitrate_bps), period_s_(period_s) {
    try {
      bus_.open(cfg.interface);
    } catch (const can::SocketCanSetupError& e) {
      throw std::runtime_error("rig.can.interface = \"" + cfg.interface + "\": " + e.what());
    }
    rig_.emplace(bus_, clock_, cfg);
    try {
      bus_.set_filters(rig_->receive_ids());
    } catch (const can::SocketCanSetupError& e) {
      throw std::runtime_error(std::string("rig.can: receive filters: ") + e.what());
    }
  }
  // Exit path: quick stop, then wait until the drive confirms "disable voltage" (or its timeout).
  ~SocketCanRig() override {
    if (rig_) rig_->disable_blocking();
  }
  SocketCanRig(const SocketCanRig&) = delete;
  SocketCanRig& operator=(const SocketCanRig&) = delete;
  bool start() override {
    if (!rig_->start()) return false;
    const auto load = rig_->bus_load(period_s_);
    spdlog::info("can: drive and sensor node booted on {}; per {:.1f} ms cycle {:.2f} frames, {:.1f} bits (worst-case "
                 "stuffing) = {:.1f} % of {} bit/s",
                 bus_.interface_name(), period_s_ * 1e3, load.frames_per_cycle, load.bits_per_cycle,
                 100.0 * load.load_fraction, cfg_bitrate_);
    return true;
  }
  void stop() override { rig_->stop(); }
  [[nodiscard]] std::string error() const override { return rig_->error(); }
  [[nodiscard]] std::string describe(const hal::RigFault& f) const override { return rig_->describe(f); }
  hal::RigMeasurement read() override { return rig_->read(); }
  void command(double rate) override { rig_->command(rate); }
  void command_torque(double torque_Nm) override { rig_->command_torque(torque_Nm); }
  [[nodiscard]] bool torque_mode() const override { return rig_->torque_mode(); }
  void end_cycle(std::uint64_t period_ns) override { rig_->end_cycle(period_ns); }
  void request_enable() override { rig_->request_enable(); }
  void request_disable(bool fault) override { rig_->request_disable(fault); }
  void present(const VirtualView& view) override { rig_->present(view); }
  [[nodiscard]] hal::RigStatus status() const override { return rig_->status(); }
  [[nodiscard]] hal::RigFault fault() const override { return rig_->fault(); }

 private:
  std::uint32_t cfg_bitrate_;
  double period_s_;
  can::SocketCanBus bus_;
  can::MonotonicClock clock_;
  std::optional<can::CanRig> rig_;
};

}  // namespace

std::unique_ptr<hal::Rig> make_rig(const config::Config& cfg) {
  if (cfg.rig_backend == config::RigBackend::kVirtual) return make_virtual_rig(cfg);
  return std::make_unique<SocketCanRig>(cfg.can_rig, cfg.simulator.dt_s);
}

}  // namespace bikesim::daemon
