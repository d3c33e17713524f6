#pragma once
// CycleRecord / LoopCounters -> the DDS samples (field meanings in idl/bikesim_types.idl).
#include <cstdint>
#include <string>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/loop_counters.hpp"
#include "bikesim/dds/types.hpp"

namespace bikesim::dds {

// Pose of one cycle; `pitch_rad` is passed separately (from the record or computed by the publisher).
[[nodiscard]] Pose pose_from_record(const core::CycleRecord& record, double pitch_rad);

// Status from the newest record and, when available (`counters` non-null), the loop counters.
// Without counters: cycles = record.cycle + 1, overruns = record.overruns, uptime = record.t_s, latency
// latency p50/p99/max unknown (NaN).
[[nodiscard]] Status status_from(const core::CycleRecord* record, const core::LoopCounters* counters,
                                 const std::string& fault_text, std::uint64_t now_realtime_ns);

}  // namespace bikesim::dds
