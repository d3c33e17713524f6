#pragma once
// Where the bridge's samples come from: the local state ring (same host as bikesimd) or DDS (any host).
// Each source runs on its own thread(s), pushes into the Hub and never waits for the server or its clients.
#include <atomic>
#include <cstdint>
#include <string>

#include "bikesim/dds/participant.hpp"
#include "hub.hpp"

namespace bikesim::bridge {

struct RingSourceOptions {
  std::string ring_path = "/run/bikesim/state";  // bikesimd's default ipc.ring_path (docs/design.md §16)
  std::string rig_id;
  double pose_rate_hz = 120.0;
  double cycle_rate_hz = 200.0;  // decimation of the 1 kHz records on bikesim/cycle
  double status_rate_hz = 10.0;
};

// Reads the ring (read-only), waits for a daemon and re-attaches when it restarts. Returns when `stop` is
// set.
void run_ring_source(const RingSourceOptions& options, Hub& hub, const std::atomic<bool>& stop);

struct DdsSourceOptions {
  dds::ParticipantOptions participant;
  std::string rig_id;  // used when a sample carries no rig id of its own
};

// Subscribes to bikesim/pose and bikesim/status. Throws std::runtime_error when DDS cannot be set up.
class DdsSource {
 public:
  DdsSource(const DdsSourceOptions& options, Hub& hub);
  ~DdsSource();
  DdsSource(const DdsSource&) = delete;
  DdsSource& operator=(const DdsSource&) = delete;
  void run(const std::atomic<bool>& stop);  // blocks until stop (runs the status reader on a second thread)

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace bikesim::bridge
