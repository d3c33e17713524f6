#pragma once
// Subscriber-side bookkeeping of the pose stream: freshness (stale = older than a maximum age), loss from
// cycle gaps (publisher misses included: the subscriber cannot tell them apart), out-of-order samples, rate
// and latency (receive time - stamp_ns) per window and over the run.
#include <cstdint>
#include <vector>

#include "bikesim/dds/latency_percentiles.hpp"
#include "bikesim/dds/types.hpp"

namespace bikesim::dds {

struct PoseStreamOptions {
  double loop_rate_hz = kLoopRateHz;         // rate of `cycle`
  double pose_rate_hz = kDefaultPoseRateHz;  // nominal publish rate (expected cycle step = loop / pose)
  std::uint64_t max_age_ns = 100'000'000;    // older samples are stale
};

struct PoseObservation {
  bool stale = false;
  bool out_of_order = false;      // cycle not after the previous sample's
  std::uint64_t lost_before = 0;  // samples newly found missing before this one (from the cycle span)
  double age_us = 0.0;            // receive - stamp (negative if the clocks disagree)
};

struct PoseStreamSummary {
  std::uint64_t received = 0;
  std::uint64_t live = 0;
  std::uint64_t stale = 0;
  std::uint64_t lost = 0;
  std::uint64_t out_of_order = 0;
  double rate_hz = 0.0;     // (received - 1) / (last receive - first receive)
  double loss_ratio = 0.0;  // lost / (received + lost)
  Percentiles latency_us;   // over all received samples
};

class PoseStreamStats {
 public:
  explicit PoseStreamStats(PoseStreamOptions options = {});

  PoseObservation observe(const Pose& pose, std::uint64_t receive_realtime_ns);
  // Summary since the previous take_window() (or the start), then starts a new window.
  [[nodiscard]] PoseStreamSummary take_window();
  [[nodiscard]] PoseStreamSummary total() const;

 private:
  struct Accumulator {
    std::uint64_t received = 0, stale = 0, lost = 0, out_of_order = 0;
    std::uint64_t first_receive_ns = 0, last_receive_ns = 0;
    std::vector<double> latency_us;
    void add(const PoseObservation& o, std::uint64_t receive_ns);
    [[nodiscard]] PoseStreamSummary summary() const;
  };
  PoseStreamOptions options_;
  bool have_previous_ = false;
  std::uint64_t previous_cycle_ = 0;
  std::uint64_t first_cycle_ = 0;
  std::uint64_t in_order_ = 0;       // samples received in order since the first
  std::int64_t lost_accounted_ = 0;  // missing samples already reported
  Accumulator window_, total_;
};

}  // namespace bikesim::dds
