#include "startup_heartbeat.hpp"

#include <chrono>

namespace bikesim::daemon {

void StartupHeartbeat::start(ipc::StateRingWriter& ring) {
  thread_ = std::jthread([&ring](const std::stop_token& stop) {
    while (!stop.stop_requested()) {
      ring.heartbeat_now();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
}

void StartupHeartbeat::stop() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace bikesim::daemon
