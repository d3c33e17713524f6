#pragma once
// Timing counters of the 1 kHz loop, kept by the RT thread and mirrored into the state-ring header.
// POD of 8-byte words (relaxed-atomic copyable).
#include <cstddef>
#include <cstdint>

namespace bikesim::core {

// Wake-up latency histogram: 1 us bins [0, 1 us), [1, 2 us), ..., the last bin collects everything >=
// (kBins-1) us.
inline constexpr std::size_t kLatencyHistogramBins = 1024;

struct LoopCounters {
  std::uint64_t cycles = 0;             // completed cycles
  std::uint64_t overruns = 0;           // missed periods (skipped, phase kept)
  std::uint64_t overrun_events = 0;     // cycles after which at least one period was skipped
  std::uint64_t max_latency_ns = 0;     // worst wake-up latency
  std::uint64_t max_compute_ns = 0;     // worst compute time of one cycle
  std::uint64_t start_realtime_ns = 0;  // CLOCK_REALTIME when the loop started (uptime = now - this)
  std::uint64_t latency_histogram_us[kLatencyHistogramBins] = {};
};

}  // namespace bikesim::core
