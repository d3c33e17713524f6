#include "bikesim/can/socketcan_rig.hpp"

namespace bikesim::can {

SocketCanRig::SocketCanRig(const CanRigConfig& cfg) {
  try {
    bus_.open(cfg.interface);
  } catch (const SocketCanSetupError& e) {
    throw SocketCanRigError(SocketCanRigError::Step::kOpen, e);
  }
  rig_.emplace(bus_, clock_, cfg);
  try {
    bus_.set_filters(rig_->receive_ids());
  } catch (const SocketCanSetupError& e) {
    throw SocketCanRigError(SocketCanRigError::Step::kReceiveFilters, e);
  }
}

SocketCanRig::~SocketCanRig() {
  if (rig_) (void)rig_->disable_blocking();
}

}  // namespace bikesim::can
