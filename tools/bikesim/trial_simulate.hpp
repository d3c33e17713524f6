#pragma once
// `bikesim simulate --protocol FILE --out DIR`: a trial protocol offline, on the virtual rig with a rider
// model, in virtual time; the same run folder as `bikesimctl trial run` (docs/run-folder.md). Also one point
// of `bikesim sweep`.
#include <array>
#include <optional>
#include <string>

#include "bikesim/config/protocol_file.hpp"
#include "bikesim/trial/trial_recorder.hpp"
#include "virtual_setup.hpp"

namespace bikesim::tools {

struct TrialSimOptions {
  std::string protocol_path;
  std::string config_path;  // base configuration (parameters, rig, limits); default built-in
  std::string out_dir;
  std::string subject = "virtual";  // subject id written to run.json
  RiderOptions rider;
  std::optional<std::uint64_t> protocol_seed;  // overrides [protocol].seed
  std::optional<double> speed_mps;             // overrides every phase's speed (sweeps)
  std::optional<std::array<double, 4>> x0_deg;
  bool force = false;
  bool quiet = false;
};

struct TrialSimResult {
  trial::RunStats stats;
  std::string final_state;
  std::string dir;
};

// A trial checked and ready to run: the effective configuration, the protocol and its schedule.
struct PreparedTrial {
  config::Config cfg;
  config::ProtocolFile protocol;
  core::TrialSchedule schedule;
};

// Loads and checks everything but the output folder; throws config::ConfigError / ProtocolFileError /
// std::invalid_argument naming the input. Nothing is written.
[[nodiscard]] PreparedTrial prepare_trial(const TrialSimOptions& options);
// Creates the run folder (refused if it exists, unless options.force) and runs the trial.
TrialSimResult run_prepared_trial(const PreparedTrial& trial, const TrialSimOptions& options);
// Both: everything is checked before the first cycle and nothing is written on a problem.
TrialSimResult run_trial_offline(const TrialSimOptions& options);

}  // namespace bikesim::tools
