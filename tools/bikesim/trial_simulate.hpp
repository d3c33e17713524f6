#pragma once
// `bikesim simulate --protocol FILE --out DIR`: a trial protocol offline, on the virtual rig with a rider model, in
// virtual time; the same run folder as `bikesimctl trial run` (docs/run-folder.md). Also one point of `bikesim sweep`.
#include <array>
#include <optional>
#include <string>

#include "bikesim/trial/trial_recorder.hpp"
#include "virtual_setup.hpp"

namespace bikesim::tools {

struct TrialSimOptions {
  std::string protocol_path;
  std::string config_path;                  // base configuration (parameters, rig, limits); default built-in
  std::string out_dir;
  std::string subject = "virtual";          // subject id written to run.json
  RiderOptions rider;
  std::optional<std::uint64_t> protocol_seed;  // overrides [protocol].seed
  std::optional<double> speed_mps;          // overrides every phase's speed (sweeps)
  std::optional<std::array<double, 4>> x0_deg;
  bool force = false;
  bool quiet = false;
};

struct TrialSimResult {
  trial::RunStats stats;
  std::string final_state;
  std::string dir;
};

// Everything is checked (protocol, configuration, rider, output folder) before the first cycle: a problem throws
// config::ConfigError or std::invalid_argument (exit 2/78) and nothing is written.
TrialSimResult run_trial_offline(const TrialSimOptions& options);

}  // namespace bikesim::tools
