#pragma once
// Until the RT loop takes over, a start-up thread keeps the ring's heartbeat fresh (rig boot can take
// seconds), so that bikesimctl sees a starting daemon, not a dead one. Joined by stop() or on destruction.
#include <atomic>
#include <thread>

#include "bikesim/ipc/state_ring_writer.hpp"

namespace bikesim::daemon {

class StartupHeartbeat {
 public:
  StartupHeartbeat() = default;
  StartupHeartbeat(const StartupHeartbeat&) = delete;
  StartupHeartbeat& operator=(const StartupHeartbeat&) = delete;
  ~StartupHeartbeat() { stop(); }

  void start(ipc::StateRingWriter& ring);
  // From here on only the RT loop writes the ring.
  void stop();

 private:
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace bikesim::daemon
