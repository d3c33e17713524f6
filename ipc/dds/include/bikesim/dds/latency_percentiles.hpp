#pragma once
// Percentiles of latency samples: from the loop's 1 us histogram (LoopCounters) and from a list of values.
#include <cstdint>
#include <vector>

#include "bikesim/core/loop_counters.hpp"

namespace bikesim::dds {

// q in [0, 1]. Upper edge of the 1 us bin that holds the q-quantile, in us (the last bin has no upper edge:
// its lower edge is returned). NaN when the histogram is empty.
[[nodiscard]] double histogram_percentile_us(const core::LoopCounters& counters, double q);

struct Percentiles {
  std::uint64_t count = 0;
  double p50 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};
// Nearest-rank percentiles of `values` (reordered in place). All zero when empty.
[[nodiscard]] Percentiles percentiles(std::vector<double>& values);

}  // namespace bikesim::dds
