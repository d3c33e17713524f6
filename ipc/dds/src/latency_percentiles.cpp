#include "bikesim/dds/latency_percentiles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bikesim::dds {

double histogram_percentile_us(const core::LoopCounters& counters, double q) {
  std::uint64_t total = 0;
  for (auto n : counters.latency_histogram_us) total += n;
  if (total == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto rank =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total))));
  std::uint64_t seen = 0;
  for (std::size_t bin = 0; bin < core::kLatencyHistogramBins; ++bin) {
    seen += counters.latency_histogram_us[bin];
    if (seen >= rank) {
      return bin + 1 == core::kLatencyHistogramBins ? static_cast<double>(bin) : static_cast<double>(bin + 1);
    }
  }
  return static_cast<double>(core::kLatencyHistogramBins - 1);
}

Percentiles percentiles(std::vector<double>& values) {
  Percentiles p;
  p.count = values.size();
  if (values.empty()) return p;
  auto at_rank = [&](double q) {
    auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    rank = std::clamp<std::size_t>(rank, 1, values.size());
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank - 1), values.end());
    return values[rank - 1];
  };
  p.p50 = at_rank(0.50);
  p.p99 = at_rank(0.99);
  p.max = *std::max_element(values.begin(), values.end());
  return p;
}

}  // namespace bikesim::dds
