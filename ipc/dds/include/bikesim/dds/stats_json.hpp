#pragma once
// The JSON objects of the pose stream statistics, shared by bikesimctl pose and the DDS benchmarks: one key
// per member, named as the member, so that `nlohmann::json j = summary;` writes them (the macro also gives
// from_json). nlohmann objects are sorted maps: the order of the names here does not reach the output.
#include <nlohmann/json.hpp>

#include "bikesim/dds/latency_percentiles.hpp"
#include "bikesim/dds/pose_stream_stats.hpp"

namespace bikesim::dds {

// {p50, p99, max}: not `count`, which the summary holds as `received` and a publisher's write_us never had.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Percentiles, p50, p99, max)

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PoseStreamSummary, received, live, stale, lost, out_of_order, rate_hz,
                                   loss_ratio, latency_us)

}  // namespace bikesim::dds
