#pragma once
// The DDS side of bikesimd: a PosePublisher thread fed from the daemon's own state ring (never from the RT
// thread).
#include <memory>

#include "bikesim/config/config.hpp"

namespace bikesim::daemon {

class PoseBridge {
 public:
  // Attaches a reader to the ring at cfg.ipc.ring_path and creates the DDS entities (throws
  // std::runtime_error naming the profile file, the profile or the attach problem). Create it before the RT
  // thread exists.
  explicit PoseBridge(const config::Config& cfg);
  ~PoseBridge();
  PoseBridge(const PoseBridge&) = delete;
  PoseBridge& operator=(const PoseBridge&) = delete;
  void start();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bikesim::daemon
