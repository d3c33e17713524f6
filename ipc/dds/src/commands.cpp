#include "bikesim/dds/commands.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string>

#include "bikesim/dds/pose_stream_stats.hpp"
#include "bikesim/dds/subscribers.hpp"

namespace bikesim::dds {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kSlice = std::chrono::milliseconds(100);  // wake-up granularity for interrupts and per-second lines

bool is_interrupted(const std::atomic<bool>* flag) { return flag != nullptr && flag->load(); }

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

nlohmann::json summary_json(const PoseStreamSummary& s, const char* type) {
  return {{"type", type},
          {"received", s.received},
          {"live", s.live},
          {"stale", s.stale},
          {"lost", s.lost},
          {"out_of_order", s.out_of_order},
          {"loss_ratio", s.loss_ratio},
          {"rate_hz", s.rate_hz},
          {"latency_us", {{"p50", s.latency_us.p50}, {"p99", s.latency_us.p99}, {"max", s.latency_us.max}}}};
}

void print_summary(std::ostream& out, const PoseStreamSummary& s, bool json, const char* type) {
  if (json) {
    out << summary_json(s, type).dump() << '\n';
    return;
  }
  out << type << ": rate " << fixed(s.rate_hz, 1) << " Hz, received " << s.received << ", lost " << s.lost << " ("
      << fixed(100.0 * s.loss_ratio, 2) << " %), stale " << s.stale << ", out of order " << s.out_of_order
      << ", latency p50 " << fixed(s.latency_us.p50, 0) << " us p99 " << fixed(s.latency_us.p99, 0) << " us max "
      << fixed(s.latency_us.max, 0) << " us\n";
}

void print_pose(std::ostream& out, const Pose& p, const PoseObservation& o, bool json) {
  if (json) {
    out << nlohmann::json{{"type", "pose"},
                          {"stamp_ns", p.stamp_ns()},
                          {"cycle", p.cycle()},
                          {"x_m", p.x_m()},
                          {"y_m", p.y_m()},
                          {"pitch_rad", p.pitch_rad()},
                          {"yaw_rad", p.yaw_rad()},
                          {"roll_rad", p.roll_rad()},
                          {"steer_rad", p.steer_rad()},
                          {"rear_wheel_angle_rad", p.rear_wheel_angle_rad()},
                          {"speed_mps", p.speed_mps()},
                          {"age_us", o.age_us},
                          {"stale", o.stale},
                          {"lost_before", o.lost_before}}
               .dump()
        << '\n';
    return;
  }
  out << (o.stale ? "STALE " : "") << "cycle " << p.cycle() << "  x " << fixed(p.x_m(), 3) << " m  y "
      << fixed(p.y_m(), 3) << " m  yaw " << fixed(p.yaw_rad(), 4) << "  roll " << fixed(p.roll_rad(), 4) << "  steer "
      << fixed(p.steer_rad(), 4) << "  pitch " << fixed(p.pitch_rad(), 4) << " rad  wheel "
      << fixed(p.rear_wheel_angle_rad(), 3) << " rad  v " << fixed(p.speed_mps(), 2) << " m/s  age "
      << fixed(o.age_us / 1e3, 2) << " ms\n";
}

}  // namespace

int run_pose_command(const PoseCommandOptions& options, std::ostream& out, std::ostream& err,
                     const std::atomic<bool>* interrupted) {
  if (!(options.max_age_ms > 0.0) || !(options.timeout_s >= 0.0) || !(options.pose_rate_hz > 0.0)) {
    err << "bikesimctl pose: --max-age-ms and --rate-hz must be > 0, --timeout-s >= 0\n";
    return 2;
  }
  std::unique_ptr<PoseSubscriber> subscriber;
  PoseStreamOptions stream_options;
  stream_options.pose_rate_hz = options.pose_rate_hz;
  stream_options.max_age_ns = static_cast<std::uint64_t>(options.max_age_ms * 1e6);
  std::unique_ptr<PoseStreamStats> stats;
  try {
    stats = std::make_unique<PoseStreamStats>(stream_options);
    PoseSubscriberOptions sub_options;
    sub_options.participant = options.participant;
    subscriber = std::make_unique<PoseSubscriber>(sub_options);
  } catch (const std::exception& e) {
    err << "bikesimctl pose: " << e.what() << '\n';
    return 2;
  }

  std::uint64_t live = 0;
  auto last_sample = Clock::now();
  auto next_window = Clock::now() + std::chrono::seconds(1);
  int rc = 0;
  while (!is_interrupted(interrupted) && (options.count == 0 || live < options.count)) {
    ReceivedPose r;
    if (subscriber->take(r, kSlice)) {
      last_sample = Clock::now();
      const auto o = stats->observe(r.pose, r.receive_realtime_ns);
      if (!o.stale) ++live;
      if (!options.summary) print_pose(out, r.pose, o, options.json);
    } else if (options.timeout_s > 0.0 &&
               Clock::now() - last_sample > std::chrono::duration<double>(options.timeout_s)) {
      err << "bikesimctl pose: no sample on " << kPoseTopic << " (domain " << options.participant.domain_id
          << ") for " << options.timeout_s << " s\n";
      rc = 1;
      break;
    }
    if (options.summary && Clock::now() >= next_window) {
      next_window += std::chrono::seconds(1);
      print_summary(out, stats->take_window(), options.json, "window");
    }
  }
  print_summary(out, stats->total(), options.json, "summary");
  out.flush();
  return rc;
}

int run_status_command(const StatusCommandOptions& options, std::ostream& out, std::ostream& err,
                       const std::atomic<bool>* interrupted) {
  if (!(options.timeout_s > 0.0)) {
    err << "bikesimctl dds-status: --timeout-s must be > 0\n";
    return 2;
  }
  std::unique_ptr<StatusSubscriber> subscriber;
  try {
    subscriber = std::make_unique<StatusSubscriber>(options.participant);
  } catch (const std::exception& e) {
    err << "bikesimctl dds-status: " << e.what() << '\n';
    return 2;
  }
  std::uint64_t printed = 0;
  auto last = Clock::now();
  while (!is_interrupted(interrupted) && (options.count == 0 || printed < options.count)) {
    Status s;
    if (!subscriber->take(s, kSlice)) {
      if (Clock::now() - last > std::chrono::duration<double>(options.timeout_s)) {
        err << "bikesimctl dds-status: no status on " << kStatusTopic << " (domain " << options.participant.domain_id
            << ") within " << options.timeout_s << " s\n";
        return 1;
      }
      continue;
    }
    last = Clock::now();
    ++printed;
    if (options.json) {
      out << nlohmann::json{{"type", "status"},
                            {"stamp_ns", s.stamp_ns()},
                            {"state", s.state()},
                            {"state_name", s.state_name().to_string()},
                            {"fault_code", s.fault_code()},
                            {"fault_text", s.fault_text().to_string()},
                            {"speed_mps", s.speed_mps()},
                            {"cycles", s.cycles()},
                            {"overruns", s.overruns()},
                            {"wake_latency_us",
                             {{"p50", s.wake_latency_p50_us()},
                              {"p99", s.wake_latency_p99_us()},
                              {"max", s.wake_latency_max_us()}}},
                            {"uptime_s", s.uptime_s()}}
                 .dump()
          << '\n';
    } else {
      out << "state " << s.state_name().to_string() << "  fault " << s.fault_code()
          << (s.fault_text().size() > 0 ? " (" + s.fault_text().to_string() + ")" : std::string()) << "  v "
          << fixed(s.speed_mps(), 2) << " m/s  cycles " << s.cycles() << "  overruns " << s.overruns()
          << "  wake latency p50 " << fixed(s.wake_latency_p50_us(), 0) << " us p99 " << fixed(s.wake_latency_p99_us(), 0)
          << " us max " << fixed(s.wake_latency_max_us(), 0) << " us  uptime " << fixed(s.uptime_s(), 1) << " s\n";
    }
  }
  out.flush();
  return 0;
}

}  // namespace bikesim::dds
