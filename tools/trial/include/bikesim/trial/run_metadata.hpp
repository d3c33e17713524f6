#pragma once
// The pieces of run.json (docs/run-folder.md): build, host and time, the named codes, the effective
// configuration and model parameters, the protocol and its schedule.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/config/protocol_file.hpp"
#include "bikesim/core/trial_protocol.hpp"

namespace bikesim::trial {

// What differs between an offline and a daemon run in run.json's common part.
struct RunHeader {
  std::string kind;  // "offline" | "daemon"
  std::string rig;   // "virtual" | the daemon's ring path
  std::string subject;
  std::uint64_t start_realtime_ns = 0;
  std::uint64_t start_cycle = 0;
  std::string time_base;
};

// "2026-12-15T14:08:20.123456Z"
[[nodiscard]] std::string utc_iso8601(std::uint64_t realtime_ns);
[[nodiscard]] std::string host_name();

// {"version", "commit", "host"}: commit is the short hash of --version, "-dirty" if the tree had changes.
[[nodiscard]] nlohmann::json build_json();
// Every state, fault and rig-health code with its name (docs/codes.md).
[[nodiscard]] nlohmann::json codes_json();
// {"source", "effective": {key: value text}, "dt_s"}.
[[nodiscard]] nlohmann::json config_json(const config::Config& cfg);
// The 26 parameters of Meijaard 2007 Table 1 by name.
[[nodiscard]] nlohmann::json parameters_json(const core::BicycleParameters& p);
// {"path", "name", "description", "seed", "text", "total_cycles", "phases": [...]}.
[[nodiscard]] nlohmann::json protocol_json(const config::ProtocolFile& file,
                                           const core::TrialSchedule& schedule, double dt_s);
// The requested command (kind and parameters) of a schedule action.
[[nodiscard]] nlohmann::json action_json(const core::TrialAction& a, double dt_s);
// run.json without its end: format, kind, rig, subject, build, start, config, parameters, protocol, codes;
// "completed": false until the caller finishes it.
[[nodiscard]] nlohmann::json run_header(const RunHeader& h, const config::Config& cfg,
                                        const config::ProtocolFile& file,
                                        const core::TrialSchedule& schedule);
// "amplitude_Nm=20;duration_cycles=100;..." for events.csv.
[[nodiscard]] std::string action_detail(const core::TrialAction& a);

}  // namespace bikesim::trial
