#include "bikesim/daemon/rig_factory.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>

#include "bikesim/can/socketcan_rig.hpp"

namespace bikesim::daemon {

namespace {

// The CAN backend, logging the bus load once the nodes have booted.
class LoggedSocketCanRig final : public can::SocketCanRig {
 public:
  LoggedSocketCanRig(const can::CanRigConfig& cfg, double period_s)
      : SocketCanRig(cfg), period_s_(period_s) {}
  bool start() override {
    if (!SocketCanRig::start()) return false;
    const auto load = can_rig().bus_load(period_s_);
    spdlog::info(
        "can: drive and sensor node booted on {}; per {:.1f} ms cycle {:.2f} frames, {:.1f} bits (worst-case "
        "stuffing) = {:.1f} % of {} bit/s",
        bus().interface_name(), period_s_ * 1e3, load.frames_per_cycle, load.bits_per_cycle,
        100.0 * load.load_fraction, can_rig().config().bitrate_bps);
    return true;
  }

 private:
  double period_s_;
};

// The CAN backend; a set-up failure names the key it is about.
std::unique_ptr<hal::Rig> make_can_rig(const config::Config& cfg) {
  try {
    return std::make_unique<LoggedSocketCanRig>(cfg.can_rig, cfg.simulator.dt_s);
  } catch (const can::SocketCanRigError& e) {
    if (e.step() == can::SocketCanRigError::Step::kOpen)
      throw std::runtime_error("rig.can.interface = \"" + cfg.can_rig.interface + "\": " + e.what());
    throw std::runtime_error(std::string("rig.can: receive filters: ") + e.what());
  }
}

}  // namespace

std::unique_ptr<hal::Rig> make_rig(const config::Config& cfg) {
  if (cfg.rig_backend == config::RigBackend::kVirtual) return make_virtual_rig(cfg);
  return make_can_rig(cfg);
}

}  // namespace bikesim::daemon
