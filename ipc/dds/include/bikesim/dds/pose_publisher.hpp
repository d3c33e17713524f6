#pragma once
// The pose/status publisher thread of bikesimd (docs/design.md §9, issue 6).
// Construct it (DDS entities are created in the constructor) and start() it BEFORE the RT thread switches to
// SCHED_FIFO: threads inherit the creator's policy, and Fast DDS starts its own threads at participant
// creation. It never touches the RT thread: it only calls `latest` (e.g. a StateRingReader) from its own
// thread.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/loop_counters.hpp"
#include "bikesim/dds/participant.hpp"

namespace bikesim::dds {

// Copies the newest sample into the argument; false = none available (yet). Called at 120 Hz from the
// publisher thread only.
using SampleSource = std::function<bool(core::CycleRecord&)>;
// Copies the loop counters (for Status: cycles, overruns, wake-latency percentiles, uptime); false =
// unavailable.
using CountersSource = std::function<bool(core::LoopCounters&)>;
// Rear-frame pitch for (roll, steer), warm-started with the previous pitch (`guess_rad`). See
// make_pitch_function.
using PitchFunction = std::function<double(double roll_rad, double steer_rad, double guess_rad)>;
// Human-readable text of a fault code (Status.fault_text, at most 128 characters are sent).
using FaultTextFunction = std::function<std::string(std::uint64_t fault_code)>;

struct PosePublisherOptions {
  ParticipantOptions participant;
  // The DDS key of every Pose and Status written (one instance per daemon): 1..64 bytes (the IDL bound).
  std::string rig_id = "rig";
  double pose_rate_hz = kDefaultPoseRateHz;
  double status_rate_hz = kDefaultStatusRateHz;  // rounded to every N-th pose tick
  // Pitch: from the sample's pitch_rad, unless it is not finite or `always_compute_pitch` is set; then from
  // `pitch` (required in that case; without it a non-finite pitch is sent as is).
  bool always_compute_pitch = false;
  double initial_pitch_guess_rad = 0.0;
};

struct PosePublisherStats {
  std::uint64_t ticks = 0;  // 120 Hz deadlines handled
  std::uint64_t poses_written = 0;
  std::uint64_t statuses_written = 0;
  std::uint64_t write_failures = 0;         // DataWriter::write returned false
  std::uint64_t no_sample_ticks = 0;        // source had no sample
  std::uint64_t repeated_sample_ticks = 0;  // source's cycle did not advance: nothing written
  std::uint64_t missed_deadlines = 0;       // ticks skipped because the thread woke more than a period late
  // Pose DataWriter::write() duration, CLOCK_MONOTONIC, over the whole run.
  double write_p50_us = 0.0, write_p99_us = 0.0, write_max_us = 0.0;
};

class PosePublisher {
 public:
  // Creates the participant, topics and writers (throws std::runtime_error with the reason). No thread yet.
  PosePublisher(PosePublisherOptions options, SampleSource latest, CountersSource counters = {},
                PitchFunction pitch = {}, FaultTextFunction fault_text = {});
  ~PosePublisher();  // stop(), then deletes the DDS entities
  PosePublisher(const PosePublisher&) = delete;
  PosePublisher& operator=(const PosePublisher&) = delete;

  void start();  // starts the thread (SCHED_OTHER); no-op if running
  void stop();   // asks the thread to finish and joins it; idempotent; no DDS write after it returns

  [[nodiscard]] bool running() const { return thread_.joinable(); }
  [[nodiscard]] PosePublisherStats stats() const;

 private:
  struct Impl;
  void run();
  PosePublisherOptions options_;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stop_requested_{false};
  std::thread thread_;
};

}  // namespace bikesim::dds
