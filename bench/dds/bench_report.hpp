#pragma once
// What the two DDS benchmarks share: their common options, the loopback check, the publisher's statistics and
// the result line (one JSON object per implementation, same fields for both).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "bikesim/dds/loopback_guard.hpp"
#include "bikesim/dds/pose_stream_stats.hpp"
#include "bikesim/dds/stats_json.hpp"

namespace bikesim::dds::bench {

// The options of both benchmarks; each passes its own default domain, so that the two can run side by side.
struct RunOptions {
  double seconds = 10.0;
  double warmup_s = 1.0;
  std::uint32_t domain = 0;
};

inline void add_run_options(CLI::App& app, RunOptions& o) {
  app.add_option("--seconds", o.seconds, "measured duration [s]")->check(CLI::PositiveNumber);
  app.add_option("--warmup-s", o.warmup_s, "discovery/warm-up time not measured [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
}

// False (the reason on stderr) unless only the loopback interface is up: the benchmarks run under netns-run.
inline bool loopback_only() {
  try {
    ensure_loopback_only();
    return true;
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return false;
  }
}

// What the publisher process reports of its run; all 0 when its statistics line did not arrive.
struct PublisherStats {
  std::uint64_t written = 0;
  std::uint64_t missed = 0;  // deadlines it skipped
  Percentiles write_us;      // write() cost; `count` unused
};

// Reads the publisher's JSON line: `write_us` {p50, p99, max} and the two counts, under the keys its program
// uses.
inline PublisherStats publisher_stats(const nlohmann::json& j, const char* written_key,
                                      const char* missed_key) {
  PublisherStats p;
  if (!j.is_object()) return p;
  p.written = j.at(written_key);
  p.missed = j.at(missed_key);
  j.at("write_us").get_to(p.write_us);
  return p;
}

// The summary's fields (stats_json.hpp) with the run's and the publisher's.
inline nlohmann::json report(const std::string& implementation, const std::string& transport, double seconds,
                             const PoseStreamSummary& s, const PublisherStats& publisher) {
  nlohmann::json j = s;
  j.update({{"type", "dds_bench"},
            {"implementation", implementation},
            {"transport", transport},
            {"seconds", seconds},
            {"written", publisher.written},
            // Deadlines the publisher itself skipped (woke > 1 period late: CPU starvation), part of `lost`.
            {"publisher_missed", publisher.missed},
            {"write_us", publisher.write_us}});
  return j;
}

}  // namespace bikesim::dds::bench
