#include "startup_heartbeat.hpp"

#include <chrono>

namespace bikesim::daemon {

void StartupHeartbeat::start(ipc::StateRingWriter& ring) {
  thread_ = std::thread([&ring, this] {
    while (!done_.load()) {
      ring.heartbeat_now();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
}

void StartupHeartbeat::stop() {
  done_.store(true);
  if (thread_.joinable()) thread_.join();
}

}  // namespace bikesim::daemon
