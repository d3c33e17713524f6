// bikesim-dds-testpub: the daemon's PosePublisher fed by a synthetic 1 kHz source (synthetic_source.hpp),
// so DDS tests and the benchmark need no daemon. Run it only through tests/support/netns-run.
// Prints one JSON line with the publisher's statistics on exit (SIGTERM/SIGINT or --seconds elapsed).
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "bikesim/dds/pitch_function.hpp"
#include "bikesim/dds/pose_publisher.hpp"
#include "bikesim/dds/stats_json.hpp"
#include "synthetic_source.hpp"

namespace bikesim::dds {
// The counters under their member names; the write() percentiles, flat in the struct (the daemon logs them
// so), go out nested as `write_us` {p50, p99, max}: what the benchmarks read (bench/dds/bench_report.hpp).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PosePublisherStats, ticks, poses_written, statuses_written, write_failures,
                                   no_sample_ticks, repeated_sample_ticks, missed_deadlines)
}  // namespace bikesim::dds

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  using namespace bikesim;
  CLI::App app{"bikesim-dds-testpub: PosePublisher on a synthetic 1 kHz source (tests and benchmark only)"};
  dds::PosePublisherOptions options;
  double seconds = 0.0;
  double stamp_offset_ms = 0.0;
  std::uint64_t fault_code = 0;
  app.add_option("--domain", options.participant.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--profile-file", options.participant.profile_file, "Fast DDS XML profile file");
  app.add_option("--profile", options.participant.profile_name, "participant profile name");
  app.add_option("--rate-hz", options.pose_rate_hz, "pose rate");
  app.add_option("--status-hz", options.status_rate_hz, "status rate");
  app.add_option("--seconds", seconds, "run time, 0 = until SIGTERM/SIGINT")->check(CLI::NonNegativeNumber);
  app.add_option("--stamp-offset-ms", stamp_offset_ms, "back-date stamp_ns by this much (stale-data tests)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fault-code", fault_code, "fault code to report in every sample");
  CLI11_PARSE(app, argc, argv);
  options.participant.require_loopback_only = true;

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);

  const auto start_mono = dds::testing::clock_ns(CLOCK_MONOTONIC);
  const auto offset_ns = static_cast<std::uint64_t>(stamp_offset_ms * 1e6);
  // The newest sample of a virtual 1 kHz loop that started with this program.
  auto latest = [&](core::CycleRecord& out) {
    const auto cycle = (dds::testing::clock_ns(CLOCK_MONOTONIC) - start_mono) / 1'000'000ULL;
    out = dds::testing::synthetic_record(cycle);
    out.fault_code = fault_code;
    out.stamp_ns = dds::testing::clock_ns(CLOCK_REALTIME) - offset_ns;
    return true;
  };
  auto fault_text = [](std::uint64_t code) { return "synthetic fault " + std::to_string(code); };
  try {
    dds::PosePublisher publisher(
        options, latest, {}, dds::make_pitch_function(dds::testing::benchmark_pitch_solver()), fault_text);
    publisher.start();
    std::cout << nlohmann::json{{"type", "ready"}, {"pid", getpid()}}.dump() << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    while (!g_stop.load() && (seconds <= 0.0 || std::chrono::steady_clock::now() - t0 <
                                                    std::chrono::duration<double>(seconds))) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    publisher.stop();
    const auto s = publisher.stats();
    nlohmann::json j = s;
    j["type"] = "publisher_stats";
    j["write_us"] = dds::Percentiles{.p50 = s.write_p50_us, .p99 = s.write_p99_us, .max = s.write_max_us};
    std::cout << j.dump() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "bikesim-dds-testpub: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
