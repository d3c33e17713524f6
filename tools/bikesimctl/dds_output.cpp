#include "dds_output.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string>

#include "bikesim/dds/pose_stream_stats.hpp"
#include "bikesim/dds/sample_json.hpp"
#include "bikesim/dds/stats_json.hpp"
#include "bikesim/dds/subscribers.hpp"

namespace bikesim::ctl {
namespace {

using namespace dds;

using Clock = std::chrono::steady_clock;
constexpr auto kSlice =
    std::chrono::milliseconds(100);  // wake-up granularity for interrupts and per-second lines

bool is_interrupted(const std::atomic<bool>* flag) { return flag != nullptr && flag->load(); }

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Samples lost between a writer and this reader: gaps in the writer's sequence numbers (a restarted writer
// starts again at 1: not a loss). Unlike `lost` (cycle gaps at the nominal rate) it does not count deadlines
// the publisher itself skipped.
struct SequenceGaps {
  std::uint64_t last = 0;
  std::uint64_t lost = 0;
  void add(std::uint64_t sequence) {
    if (last != 0 && sequence > last + 1) lost += sequence - last - 1;
    last = sequence;
  }
};

nlohmann::json summary_json(const PoseStreamSummary& s, const char* type, const std::string& rig,
                            std::uint64_t lost_in_transport) {
  nlohmann::json j = s;  // stats_json.hpp: one key per member
  j.update({{"type", type}, {"rig_id", rig}, {"lost_in_transport", lost_in_transport}});
  return j;
}

void print_summary(std::ostream& out, const PoseStreamSummary& s, bool json, const char* type,
                   const std::string& rig, std::uint64_t lost_in_transport) {
  if (json) {
    out << summary_json(s, type, rig, lost_in_transport).dump() << '\n';
    return;
  }
  out << type << ": rate " << fixed(s.rate_hz, 1) << " Hz, received " << s.received << ", lost " << s.lost
      << " (" << fixed(100.0 * s.loss_ratio, 2) << " %; " << lost_in_transport << " in transport), stale "
      << s.stale << ", out of order " << s.out_of_order << ", latency p50 " << fixed(s.latency_us.p50, 0)
      << " us p99 " << fixed(s.latency_us.p99, 0) << " us max " << fixed(s.latency_us.max, 0) << " us"
      << (rig.empty() ? "" : "  rig " + rig) << '\n';
}

void print_pose(std::ostream& out, const ReceivedPose& r, const PoseObservation& o, bool json) {
  const Pose& p = r.pose;
  if (json) {
    auto j = pose_json(rig_id_of(p), p);
    j.update({{"type", "pose"},
              {"age_us", o.age_us},
              {"stale", o.stale},
              {"lost_before", o.lost_before},
              {"sequence_number", r.sequence_number}});
    out << j.dump() << '\n';
    return;
  }
  out << (o.stale ? "STALE " : "") << "rig " << rig_id_of(p) << "  cycle " << p.cycle() << "  x "
      << fixed(p.x_m(), 3) << " m  y " << fixed(p.y_m(), 3) << " m  yaw " << fixed(p.yaw_rad(), 4)
      << "  roll " << fixed(p.roll_rad(), 4) << "  steer " << fixed(p.steer_rad(), 4) << "  pitch "
      << fixed(p.pitch_rad(), 4) << " rad  wheel " << fixed(p.rear_wheel_angle_rad(), 3) << " rad  v "
      << fixed(p.speed_mps(), 2) << " m/s  age " << fixed(o.age_us / 1e3, 2) << " ms\n";
}

// Statistics per rig_id: each daemon numbers its own cycles, so loss from cycle gaps is per rig.
class PerRigStats {
 public:
  explicit PerRigStats(const PoseStreamOptions& options) : options_(options) {
    (void)PoseStreamStats(options_);
  }
  PoseObservation observe(const ReceivedPose& r) {
    auto& rig = by_rig_[rig_id_of(r.pose)];
    if (!rig.stats) rig.stats = std::make_unique<PoseStreamStats>(options_);
    rig.window_gaps.add(r.sequence_number);
    rig.total_gaps.add(r.sequence_number);
    return rig.stats->observe(r.pose, r.receive_realtime_ns);
  }
  void print_windows(std::ostream& out, bool json) {
    if (by_rig_.empty()) print_summary(out, PoseStreamStats(options_).take_window(), json, "window", "", 0);
    for (auto& [id, rig] : by_rig_) {
      print_summary(out, rig.stats->take_window(), json, "window", id, rig.window_gaps.lost);
      rig.window_gaps.lost = 0;
    }
  }
  void print_totals(std::ostream& out, bool json) const {
    if (by_rig_.empty()) print_summary(out, PoseStreamStats(options_).total(), json, "summary", "", 0);
    for (const auto& [id, rig] : by_rig_)
      print_summary(out, rig.stats->total(), json, "summary", id, rig.total_gaps.lost);
  }

 private:
  struct Rig {
    std::unique_ptr<PoseStreamStats> stats;
    SequenceGaps window_gaps, total_gaps;
  };
  PoseStreamOptions options_;
  std::map<std::string, Rig> by_rig_;
};

}  // namespace

StreamEnd run_pose_command(const PoseCommandOptions& options, std::ostream& out, std::ostream& err,
                           const std::atomic<bool>* interrupted) {
  if (!(options.max_age_ms > 0.0) || !(options.timeout_s >= 0.0) || !(options.pose_rate_hz > 0.0)) {
    throw std::runtime_error("bikesimctl pose: --max-age-ms and --rate-hz must be > 0, --timeout-s >= 0");
  }
  std::unique_ptr<PoseSubscriber> subscriber;
  PoseStreamOptions stream_options;
  stream_options.pose_rate_hz = options.pose_rate_hz;
  stream_options.max_age_ns = static_cast<std::uint64_t>(options.max_age_ms * 1e6);
  std::unique_ptr<PerRigStats> stats;
  try {
    stats = std::make_unique<PerRigStats>(stream_options);  // validates the options
    PoseSubscriberOptions sub_options;
    sub_options.participant = options.participant;
    subscriber = std::make_unique<PoseSubscriber>(sub_options);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("bikesimctl pose: ") + e.what());
  }

  std::uint64_t live = 0;
  auto last_sample = Clock::now();
  auto next_window = Clock::now() + std::chrono::seconds(1);
  StreamEnd end = StreamEnd::kDone;
  while (!is_interrupted(interrupted) && (options.count == 0 || live < options.count)) {
    ReceivedPose r;
    if (subscriber->take(r, kSlice) && (options.rig_id.empty() || rig_id_of(r.pose) == options.rig_id)) {
      last_sample = Clock::now();
      const auto o = stats->observe(r);
      if (!o.stale) ++live;
      if (!options.summary) print_pose(out, r, o, options.json);
    } else if (options.timeout_s > 0.0 &&
               Clock::now() - last_sample > std::chrono::duration<double>(options.timeout_s)) {
      err << "bikesimctl pose: no sample on " << kPoseTopic << " (domain " << options.participant.domain_id
          << (options.rig_id.empty() ? std::string() : ", rig_id \"" + options.rig_id + "\"") << ") for "
          << options.timeout_s << " s\n";
      end = StreamEnd::kTimedOut;
      break;
    }
    if (options.summary && Clock::now() >= next_window) {
      next_window += std::chrono::seconds(1);
      stats->print_windows(out, options.json);
    }
  }
  stats->print_totals(out, options.json);
  out.flush();
  return end;
}

StreamEnd run_status_command(const StatusCommandOptions& options, std::ostream& out, std::ostream& err,
                             const std::atomic<bool>* interrupted) {
  if (!(options.timeout_s > 0.0)) throw std::runtime_error("bikesimctl dds-status: --timeout-s must be > 0");
  std::unique_ptr<StatusSubscriber> subscriber;
  try {
    subscriber = std::make_unique<StatusSubscriber>(options.participant);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("bikesimctl dds-status: ") + e.what());
  }
  std::uint64_t printed = 0;
  auto last = Clock::now();
  while (!is_interrupted(interrupted) && (options.count == 0 || printed < options.count)) {
    Status s;
    const bool got = subscriber->take(s, kSlice);
    if (!got || (!options.rig_id.empty() && rig_id_of(s) != options.rig_id)) {
      if (Clock::now() - last > std::chrono::duration<double>(options.timeout_s)) {
        err << "bikesimctl dds-status: no status on " << kStatusTopic << " (domain "
            << options.participant.domain_id
            << (options.rig_id.empty() ? std::string() : ", rig_id \"" + options.rig_id + "\"") << ") within "
            << options.timeout_s << " s\n";
        return StreamEnd::kTimedOut;
      }
      continue;
    }
    last = Clock::now();
    ++printed;
    if (options.json) {
      auto j = status_json_without_latency(rig_id_of(s), s);
      j["type"] = "status";
      j["wake_latency_us"] = Percentiles{
          .p50 = s.wake_latency_p50_us(), .p99 = s.wake_latency_p99_us(), .max = s.wake_latency_max_us()};
      out << j.dump() << '\n';
    } else {
      out << "rig " << rig_id_of(s) << "  state " << s.state_name().to_string() << "  fault "
          << s.fault_code()
          << (s.fault_text().size() > 0 ? " (" + s.fault_text().to_string() + ")" : std::string()) << "  v "
          << fixed(s.speed_mps(), 2) << " m/s  cycles " << s.cycles() << "  overruns " << s.overruns()
          << "  wake latency p50 " << fixed(s.wake_latency_p50_us(), 0) << " us p99 "
          << fixed(s.wake_latency_p99_us(), 0) << " us max " << fixed(s.wake_latency_max_us(), 0)
          << " us  uptime " << fixed(s.uptime_s(), 1) << " s\n";
    }
  }
  out.flush();
  return StreamEnd::kDone;
}

}  // namespace bikesim::ctl
