#pragma once
// The output of `bikesimctl pose` and `bikesimctl dds-status` (CLI wiring and exit codes in
// dds_commands.cpp), callable from tests (tests/dds/test_pubsub.cpp).
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <string>

#include "bikesim/dds/participant.hpp"

namespace bikesim::ctl {

// How a read of a DDS topic ended (set-up errors throw instead).
enum class StreamEnd {
  kDone,      // count reached or interrupted
  kTimedOut,  // nothing (matching) arrived within timeout_s; the message is on `err`
};

struct PoseCommandOptions {
  dds::ParticipantOptions participant;
  std::uint64_t count = 0;  // done after this many LIVE samples; 0 = until interrupted
  bool json = false;        // JSON lines instead of text
  bool summary =
      false;  // one line per second (rate, loss, stale, latency p50/p99/max) instead of every sample
  double max_age_ms = 100.0;  // older samples are reported stale, not shown as live
  double timeout_s = 0.0;     // time out when no sample arrives for this long; 0 = wait forever
  double pose_rate_hz = dds::kDefaultPoseRateHz;  // nominal rate, for loss from cycle gaps
  std::string rig_id;  // only samples of this rig (the DDS key); "" = every rig, with statistics per rig
};

// Prints the samples of bikesim/pose to `out`. Throws std::runtime_error (the message names the command and
// the bad option or the DDS problem) when the options are bad or the subscriber cannot be made. Ends with a
// summary line over the whole run (text, or JSON {"type":"summary",...}), one per rig_id seen. Loss, rate and
// latency are per rig (each daemon numbers its own cycles).
StreamEnd run_pose_command(const PoseCommandOptions& options, std::ostream& out, std::ostream& err,
                           const std::atomic<bool>* interrupted = nullptr);

struct StatusCommandOptions {
  dds::ParticipantOptions participant;
  std::uint64_t count =
      1;  // statuses to print (the first comes at once from TRANSIENT_LOCAL); 0 = until interrupted
  bool json = false;
  double timeout_s = 5.0;  // time out when no status arrives for this long
  std::string rig_id;      // only this rig's status; "" = every rig's
};

// Prints bikesim/status to `out`; set-up errors throw as run_pose_command's do.
StreamEnd run_status_command(const StatusCommandOptions& options, std::ostream& out, std::ostream& err,
                             const std::atomic<bool>* interrupted = nullptr);

}  // namespace bikesim::ctl
