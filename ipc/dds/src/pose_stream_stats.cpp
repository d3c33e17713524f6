#include "bikesim/dds/pose_stream_stats.hpp"

#include <cmath>
#include <stdexcept>

namespace bikesim::dds {

PoseStreamStats::PoseStreamStats(PoseStreamOptions options) : options_(options) {
  if (!(options_.loop_rate_hz > 0.0) || !(options_.pose_rate_hz > 0.0) ||
      options_.pose_rate_hz > options_.loop_rate_hz) {
    throw std::invalid_argument("PoseStreamStats: need 0 < pose_rate_hz <= loop_rate_hz");
  }
}

PoseObservation PoseStreamStats::observe(const Pose& pose, std::uint64_t receive_ns) {
  PoseObservation o;
  o.age_us = (static_cast<double>(receive_ns) - static_cast<double>(pose.stamp_ns())) / 1e3;
  o.stale = receive_ns > pose.stamp_ns() && receive_ns - pose.stamp_ns() > options_.max_age_ns;
  if (have_previous_ && pose.cycle() <= previous_cycle_) {
    o.out_of_order = true;
  } else if (!have_previous_) {
    first_cycle_ = pose.cycle();
    in_order_ = 1;
  } else {
    // One pose every loop/pose cycles (8.33 at 1 kHz / 120 Hz). Counted cumulatively from the first sample so
    // the publisher's wake-up jitter (it wakes late, never early: one gap longer, the next shorter) is not
    // taken for loss: expected = floor(cycle span / step + 0.15) + 1 (0.15 step absorbs the 1-cycle
    // quantization); missing = expected - samples received in order. An estimate: a late first sample can
    // hide one loss.
    ++in_order_;
    const double step = options_.loop_rate_hz / options_.pose_rate_hz;
    const auto expected = static_cast<std::int64_t>(
                              std::floor(static_cast<double>(pose.cycle() - first_cycle_) / step + 0.15)) +
                          1;
    const auto missing = expected - static_cast<std::int64_t>(in_order_);
    if (missing > lost_accounted_) {
      o.lost_before = static_cast<std::uint64_t>(missing - lost_accounted_);
      lost_accounted_ = missing;
    }
  }
  if (!o.out_of_order) {
    previous_cycle_ = pose.cycle();
    have_previous_ = true;
  }
  window_.add(o, receive_ns);
  total_.add(o, receive_ns);
  return o;
}

void PoseStreamStats::Accumulator::add(const PoseObservation& o, std::uint64_t receive_ns) {
  if (received == 0) first_receive_ns = receive_ns;
  last_receive_ns = receive_ns;
  ++received;
  stale += o.stale ? 1 : 0;
  lost += o.lost_before;
  out_of_order += o.out_of_order ? 1 : 0;
  latency_us.push_back(o.age_us);
}

PoseStreamSummary PoseStreamStats::Accumulator::summary() const {
  PoseStreamSummary s;
  s.received = received;
  s.stale = stale;
  s.live = received - stale;
  s.lost = lost;
  s.out_of_order = out_of_order;
  if (received > 1 && last_receive_ns > first_receive_ns) {
    s.rate_hz =
        static_cast<double>(received - 1) / (static_cast<double>(last_receive_ns - first_receive_ns) / 1e9);
  }
  s.loss_ratio = received + lost > 0 ? static_cast<double>(lost) / static_cast<double>(received + lost) : 0.0;
  auto copy = latency_us;
  s.latency_us = percentiles(copy);
  return s;
}

PoseStreamSummary PoseStreamStats::take_window() {
  auto s = window_.summary();
  window_ = Accumulator{};
  return s;
}

PoseStreamSummary PoseStreamStats::total() const { return total_.summary(); }

}  // namespace bikesim::dds
