#include "bikesim/dds/pose_mapping.hpp"

#include <limits>

#include "bikesim/core/run_state.hpp"
#include "bikesim/dds/latency_percentiles.hpp"

namespace bikesim::dds {

Pose pose_from_record(const core::CycleRecord& r, double pitch_rad) {
  Pose p;
  p.stamp_ns(r.stamp_ns);
  p.cycle(r.cycle);
  p.x_m(r.x_m);
  p.y_m(r.y_m);
  p.pitch_rad(pitch_rad);
  p.yaw_rad(r.psi_rad);
  p.roll_rad(r.phi_rad);
  p.steer_rad(r.delta_rad);
  p.rear_wheel_angle_rad(r.rear_wheel_angle_rad);
  p.speed_mps(r.v_mps);
  return p;
}

Status status_from(const core::CycleRecord* record, const core::LoopCounters* counters,
                   const std::string& fault_text, std::uint64_t now_realtime_ns) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Status s;
  s.stamp_ns(now_realtime_ns);
  const auto state =
      record != nullptr && record->state <= static_cast<std::uint64_t>(core::RunState::kStopped)
          ? static_cast<core::RunState>(record->state)
          : core::RunState::kInit;
  s.state(static_cast<std::uint8_t>(state));
  s.state_name(std::string(core::to_string(state)));
  s.fault_code(record != nullptr ? record->fault_code : 0);
  // Bounded string<128> in the IDL: longer texts are cut, never rejected.
  s.fault_text(fault_text.substr(0, 128));
  s.speed_mps(record != nullptr ? record->v_mps : 0.0);
  if (counters != nullptr) {
    s.cycles(counters->cycles);
    s.overruns(counters->overruns);
    s.wake_latency_p50_us(histogram_percentile_us(*counters, 0.50));
    s.wake_latency_p99_us(histogram_percentile_us(*counters, 0.99));
    s.wake_latency_max_us(static_cast<double>(counters->max_latency_ns) / 1e3);
    s.uptime_s(counters->start_realtime_ns != 0 && now_realtime_ns > counters->start_realtime_ns
                   ? static_cast<double>(now_realtime_ns - counters->start_realtime_ns) / 1e9
                   : 0.0);
  } else {
    s.cycles(record != nullptr ? record->cycle + 1 : 0);
    s.overruns(record != nullptr ? record->overruns : 0);
    s.wake_latency_p50_us(kNaN);
    s.wake_latency_p99_us(kNaN);
    s.wake_latency_max_us(kNaN);
    s.uptime_s(record != nullptr ? record->t_s : 0.0);
  }
  return s;
}

}  // namespace bikesim::dds
