#pragma once
// `bikesim sweep`: one protocol over a grid of speeds, parameter files, seeds and rider settings, on all
// cores; one run folder per point (DIR/point-0001, ...) and DIR/summary.csv with one row per point.
#include <string>
#include <vector>

namespace bikesim::tools {

struct SweepOptions {
  std::string protocol_path;
  std::string out_dir;
  std::vector<double> speeds_mps;         // empty: the protocol's own speeds
  std::vector<std::string> config_paths;  // parameter/config files; empty: the built-in defaults
  std::vector<unsigned long long>
      seeds;  // protocol seed and rig noise seed of a point; empty: the protocol's
  std::vector<std::string> riders = {"hands-off"};
  std::vector<double> rider_delays_s;  // balance rider's delay; empty: the configured one
  unsigned jobs = 0;                   // 0: every core
  bool force = false;
  bool quiet = false;
};

// Checks every point first (exit 2 / 78 naming the point's input), then runs them; returns the exit code.
int run_sweep(const SweepOptions& options);

}  // namespace bikesim::tools
