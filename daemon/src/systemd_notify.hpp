#pragma once
// sd_notify(3) protocol: READY=1, STATUS=..., WATCHDOG=1, STOPPING=1. A no-op when NOTIFY_SOCKET is unset.
#include <cstdint>
#include <string>

namespace bikesim::daemon {

class SystemdNotifier {
 public:
  SystemdNotifier();
  void ready(const std::string& status);
  void status(const std::string& status);
  void watchdog();
  void stopping(const std::string& status);
  // WatchdogSec of the unit in microseconds (0: no watchdog requested).
  [[nodiscard]] std::uint64_t watchdog_usec() const { return watchdog_usec_; }

 private:
  std::uint64_t watchdog_usec_ = 0;
};

}  // namespace bikesim::daemon
