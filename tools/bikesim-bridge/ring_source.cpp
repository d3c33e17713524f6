
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "bikesim/core/run_state.hpp"
#include "bikesim/dds/pose_mapping.hpp"
#include "bikesim/ipc/clock.hpp"
#include "bikesim/ipc/state_ring_reader.hpp"
#include "sources.hpp"

namespace bikesim::bridge {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration period_of(double rate_hz) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
}

// Waits (200 ms steps) until a live ring can be attached, or stop.
std::optional<ipc::StateRingReader> attach_when_ready(const std::string& path,
                                                      const std::atomic<bool>& stop) {
  std::string last_error;
  while (!stop.load()) {
    auto r = ipc::StateRingReader::attach(path);
    if (r.ok()) {
      std::fprintf(stderr, "bikesim-bridge: reading the state ring %s (generation %llu)\n", path.c_str(),
                   static_cast<unsigned long long>(r.value().generation()));
      return std::move(r.value());
    }
    if (r.error().message != last_error) {
      last_error = r.error().message;
      std::fprintf(stderr, "bikesim-bridge: waiting for bikesimd: %s\n", last_error.c_str());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return std::nullopt;
}

struct RingPump {
  const RingSourceOptions& options;
  Hub& hub;
  core::CycleRecord newest{};
  bool have_newest = false;
  std::uint64_t cycle_stride = 5;
  std::uint64_t next_cycle = 0;
  std::uint64_t last_pose_cycle = ~0ull;

  // Drains the ring; true if anything was read.
  bool drain(ipc::StateRingReader& reader) {
    bool any = false;
    core::CycleRecord r;
    for (int i = 0; i < 100000; ++i) {
      const auto res = reader.read_next(r);
      if (res.status == ipc::ReadStatus::kEmpty) break;
      if (res.status != ipc::ReadStatus::kOk) continue;  // lapped or torn: counted by the reader, read on
      any = true;
      newest = r;
      have_newest = true;
      if (r.cycle >= next_cycle) {
        hub.push({ChannelId::kCycle, r.stamp_ns, cycle_payload(options.rig_id, r)});
        next_cycle = r.cycle + cycle_stride;
      }
    }
    return any;
  }

  void pose() {
    if (!have_newest || newest.cycle == last_pose_cycle) return;
    last_pose_cycle = newest.cycle;
    hub.push({ChannelId::kPose, newest.stamp_ns,
              pose_payload(options.rig_id, dds::pose_from_record(newest, newest.pitch_rad))});
  }

  void status(const ipc::StateRingReader& reader) {
    if (!have_newest) return;
    const auto counters = reader.counters();
    const std::string fault =
        newest.fault_code != 0 ? std::string(core::to_string(static_cast<core::FaultCode>(newest.fault_code)))
                               : "";
    const auto now = ipc::realtime_ns();
    hub.push({ChannelId::kStatus, now,
              status_payload(options.rig_id, dds::status_from(&newest, &counters, fault, now), "ring")});
  }
};

// Serves one attached ring until stop or until the writer is gone (then returns to re-attach).
void pump_ring(ipc::StateRingReader& reader, RingPump& pump, const std::atomic<bool>& stop) {
  const auto period_ns = reader.period_ns() > 0 ? reader.period_ns() : 1'000'000ull;
  const double loop_rate_hz = 1e9 / static_cast<double>(period_ns);
  pump.cycle_stride = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(loop_rate_hz / pump.options.cycle_rate_hz)));
  reader.seek_to_newest();
  auto next_pose = Clock::now();
  auto next_status = Clock::now();
  auto last_data = Clock::now();
  while (!stop.load()) {
    const auto now = Clock::now();
    if (pump.drain(reader)) last_data = now;
    if (now >= next_pose) {
      pump.pose();
      next_pose += period_of(pump.options.pose_rate_hz);
      if (next_pose < now) next_pose = now + period_of(pump.options.pose_rate_hz);
    }
    if (now >= next_status) {
      pump.status(reader);
      next_status = now + period_of(pump.options.status_rate_hz);
    }
    if (now - last_data > std::chrono::milliseconds(500)) {
      const auto live = reader.check();
      if (live != ipc::WriterLiveness::kAlive) {
        std::fprintf(stderr, "bikesim-bridge: state ring %s: %s; re-attaching\n", reader.path().c_str(),
                     std::string(ipc::to_string(live)).c_str());
        return;
      }
      last_data = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace

void run_ring_source(const RingSourceOptions& options, Hub& hub, const std::atomic<bool>& stop) {
  RingPump pump{options, hub};
  while (!stop.load()) {
    auto reader = attach_when_ready(options.ring_path, stop);
    if (!reader) return;
    pump.have_newest = false;
    pump.next_cycle = 0;
    pump_ring(*reader, pump, stop);
  }
}

}  // namespace bikesim::bridge
