#pragma once
// A set-up step of bikesimd failed (docs/design.md §12: exceptions at set-up). what() is the line the daemon
// logs (critical); main() maps the kind to the exit code (docs/codes.md).
#include <stdexcept>
#include <string>

namespace bikesim::daemon {

class SetupError : public std::runtime_error {
 public:
  enum class Kind {
    kFailure,        // the rig, the ring, the socket or DDS could not be brought up
    kNoRtPrivilege,  // loop.require_rt = true without the privileges for mlockall / SCHED_FIFO
    kBadConfig,      // the configuration names something that cannot be used (e.g. a foreign file at
                     // ipc.ring_path)
  };
  SetupError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  [[nodiscard]] Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

}  // namespace bikesim::daemon
