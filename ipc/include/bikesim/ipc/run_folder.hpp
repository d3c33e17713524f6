#pragma once
// A run folder (docs/run-folder.md): cycles.csv (every cycle), events.csv (markers, perturbations, commands,
// state changes, faults, by cycle) and run.json (what ran, where, when, and whether it completed). Written by
// `bikesim simulate --protocol`, `bikesim sweep` and `bikesimctl trial run`. A folder that exists is refused
// unless `overwrite` (--force). Not for the RT thread.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/ipc/csv_record_writer.hpp"
#include "bikesim/ipc/result.hpp"

namespace bikesim::ipc {

struct RunEvent {
  std::uint64_t cycle = 0;
  double t_s = 0.0;
  std::string kind;  // trial | marker | perturbation | command | state | fault | rig_health | lost
  std::string name;
  std::string detail;  // key=value pairs separated by ';'
};

// Turns changes in the cycle stream into events: state (name = the new state), fault (the fault's name;
// "none" when cleared), rig_health (the names of the set bits).
class EventTracker {
 public:
  void observe(const core::CycleRecord& r, std::vector<RunEvent>& out);

 private:
  bool first_ = true;
  std::uint64_t state_ = 0, fault_ = 0, health_ = 0;
};

class RunFolder {
 public:
  static constexpr const char* kCycles = "cycles.csv";
  static constexpr const char* kEvents = "events.csv";
  static constexpr const char* kRun = "run.json";

  // Creates `dir` (and its parents). Refused (ErrorCode::kExists) when `dir` exists, unless overwrite.
  [[nodiscard]] static Result<RunFolder> create(const std::string& dir, bool overwrite);

  [[nodiscard]] CsvRecordWriter& cycles() { return cycles_; }
  void add_event(RunEvent e) { events_.push_back(std::move(e)); }
  [[nodiscard]] std::vector<RunEvent>& events() { return events_; }
  // events.csv, sorted by cycle (stable: the order of add_event within a cycle).
  [[nodiscard]] Result<void> write_events();
  // run.json, through a temporary file and rename (a reader never sees half a file). May be called more than
  // once.
  [[nodiscard]] Result<void> write_run_json(const nlohmann::json& run);
  [[nodiscard]] const std::string& dir() const { return dir_; }

  static std::string events_header() { return "cycle,t_s,kind,name,detail"; }

 private:
  std::string dir_;
  bool overwrite_ = false;
  bool written_json_ = false;  // run.json is ours to update
  CsvRecordWriter cycles_;
  std::vector<RunEvent> events_;
};

// A CSV field, quoted when it holds a comma, quote or line break (RFC 4180).
[[nodiscard]] std::string csv_field(const std::string& text);

}  // namespace bikesim::ipc
