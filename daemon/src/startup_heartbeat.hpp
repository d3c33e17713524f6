#pragma once
// Until the RT loop takes over, a start-up thread keeps the ring's heartbeat fresh (rig boot can take
// seconds), so that bikesimctl sees a starting daemon, not a dead one. Stopped and joined by stop() or on
// destruction (std::jthread).
#include <thread>

#include "bikesim/ipc/state_ring_writer.hpp"

namespace bikesim::daemon {

class StartupHeartbeat {
 public:
  void start(ipc::StateRingWriter& ring);
  // From here on only the RT loop writes the ring.
  void stop();

 private:
  std::jthread thread_;
};

}  // namespace bikesim::daemon
