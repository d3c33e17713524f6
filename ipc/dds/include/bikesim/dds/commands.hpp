#pragma once
// The logic of `bikesimctl pose` and `bikesimctl dds-status` (CLI wiring in tools/bikesimctl/dds_commands.cpp),
// callable from tests.
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <string>

#include "bikesim/dds/participant.hpp"

namespace bikesim::dds {

struct PoseCommandOptions {
  ParticipantOptions participant;
  std::uint64_t count = 0;     // exit 0 after this many LIVE samples; 0 = until interrupted
  bool json = false;           // JSON lines instead of text
  bool summary = false;        // one line per second (rate, loss, stale, latency p50/p99/max) instead of every sample
  double max_age_ms = 100.0;   // older samples are reported stale, not shown as live
  double timeout_s = 0.0;      // exit 1 when no sample arrives for this long; 0 = wait forever
  double pose_rate_hz = kDefaultPoseRateHz;  // nominal rate, for loss from cycle gaps
  std::string rig_id;          // only samples of this rig (the DDS key); "" = every rig, with statistics per rig
};

// Returns the exit code: 0 done (count reached or interrupted), 1 timeout, 2 setup error (message on `err`).
// Ends with a summary line over the whole run (text, or JSON {"type":"summary",...}), one per rig_id seen.
// Loss, rate and latency are per rig (each daemon numbers its own cycles).
int run_pose_command(const PoseCommandOptions& options, std::ostream& out, std::ostream& err,
                     const std::atomic<bool>* interrupted = nullptr);

struct StatusCommandOptions {
  ParticipantOptions participant;
  std::uint64_t count = 1;   // statuses to print (the first comes at once from TRANSIENT_LOCAL); 0 = until interrupted
  bool json = false;
  double timeout_s = 5.0;    // exit 1 when no status arrives for this long
  std::string rig_id;        // only this rig's status; "" = every rig's
};

int run_status_command(const StatusCommandOptions& options, std::ostream& out, std::ostream& err,
                       const std::atomic<bool>* interrupted = nullptr);

}  // namespace bikesim::dds
