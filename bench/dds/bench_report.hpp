#pragma once
// Shared result line of the DDS benchmarks: one JSON object per implementation, same fields for both.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "bikesim/dds/pose_stream_stats.hpp"

namespace bikesim::dds::bench {

struct WriteCost {
  double p50_us = 0, p99_us = 0, max_us = 0;
};

inline nlohmann::json report(const std::string& implementation, const std::string& transport, double seconds,
                             const PoseStreamSummary& s, std::uint64_t written,
                             std::uint64_t publisher_missed, const WriteCost& w) {
  return {{"type", "dds_bench"},
          {"implementation", implementation},
          {"transport", transport},
          {"seconds", seconds},
          {"written", written},
          // Deadlines the publisher itself skipped (woke > 1 period late: CPU starvation), part of `lost`.
          {"publisher_missed", publisher_missed},
          {"received", s.received},
          {"lost", s.lost},
          {"loss_ratio", s.loss_ratio},
          {"stale", s.stale},
          {"rate_hz", s.rate_hz},
          {"latency_us", {{"p50", s.latency_us.p50}, {"p99", s.latency_us.p99}, {"max", s.latency_us.max}}},
          {"write_us", {{"p50", w.p50_us}, {"p99", w.p99_us}, {"max", w.max_us}}}};
}

}  // namespace bikesim::dds::bench
