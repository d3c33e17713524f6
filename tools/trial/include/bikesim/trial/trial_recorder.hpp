#pragma once
// Records one trial into its run folder: every cycle into cycles.csv, the commands with their requested and
// applied cycles, markers and state changes into events.csv, and run.json at the end (docs/run-folder.md).
// The same code serves the offline run (bikesim simulate --protocol) and the daemon run (bikesimctl trial
// run).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/core/trial_protocol.hpp"
#include "bikesim/ipc/run_folder.hpp"

namespace bikesim::trial {

struct CommandOutcome {
  core::TrialAction action;
  std::uint64_t requested_cycle = 0;           // the trial's first cycle + the action's offset
  std::optional<std::uint64_t> applied_cycle;  // the first cycle whose sample shows it
  std::string outcome = "not sent";            // applied | rejected | no change | not sent
  std::string reason;                          // why rejected / not sent
  std::uint64_t seq = 0;                       // the daemon's sequence number (offline: our own count)
};

// What the cycles showed (for the sweep's summary table).
struct RunStats {
  std::uint64_t rows = 0, first_cycle = 0, last_cycle = 0;
  double sum_phi2 = 0.0, sum_delta2 = 0.0, max_abs_phi_rad = 0.0;
  std::optional<double> fallen_at_s;  // trial time of the first FALLEN sample
  std::uint64_t final_state = 0, final_fault = 0;
};

class TrialRecorder {
 public:
  TrialRecorder(ipc::RunFolder folder, const core::TrialSchedule& schedule, std::uint64_t first_cycle,
                double dt_s);

  // One cycle's sample, in cycle order. False once cycles.csv cannot be written.
  bool record(const core::CycleRecord& r);
  void command(CommandOutcome outcome) { commands_.push_back(std::move(outcome)); }
  void add_event(ipc::RunEvent e) { folder_.add_event(std::move(e)); }
  [[nodiscard]] const RunStats& stats() const { return stats_; }
  [[nodiscard]] std::uint64_t first_cycle() const { return first_cycle_; }
  [[nodiscard]] ipc::RunFolder& folder() { return folder_; }

  // The "commands" and "markers" arrays of run.json.
  [[nodiscard]] nlohmann::json commands_json() const;
  [[nodiscard]] nlohmann::json markers_json() const;

  // Closes cycles.csv, writes events.csv and `run` (completed with "commands", "markers", "recording") as
  // run.json.
  [[nodiscard]] ipc::Result<void> finish(nlohmann::json run, std::uint64_t lost_samples);

 private:
  ipc::RunFolder folder_;
  const core::TrialSchedule& schedule_;
  std::uint64_t first_cycle_;
  double dt_s_;
  ipc::EventTracker tracker_;
  std::vector<CommandOutcome> commands_;
  RunStats stats_;
};

}  // namespace bikesim::trial
