#include "bikesim/trial/run_metadata.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <ctime>

#include "bikesim/core/rig_health_names.hpp"
#include "bikesim/core/run_state.hpp"
#include "bikesim/platform/version.hpp"

namespace bikesim::trial {

using nlohmann::json;

std::string utc_iso8601(std::uint64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1000000000ull);
  std::tm tm{};
  gmtime_r(&s, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:06}Z", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, (ns % 1000000000ull) / 1000);
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// The same build information as --version (platform/version.hpp).
json build_json() {
  const platform::BuildInfo& b = platform::build_info();
  const std::string commit = std::string(b.git_commit) + (b.git_dirty ? "-dirty" : "");
  return {{"version", b.version}, {"commit", commit}, {"host", host_name()}};
}

json codes_json() {
  json states = json::object(), faults = json::object(), health = json::object();
  for (int s = 0; s <= static_cast<int>(core::RunState::kStopped); ++s)
    states[std::to_string(s)] = core::to_string(static_cast<core::RunState>(s));
  for (int f = 0; f < 256; ++f) {
    const auto name = core::to_string(static_cast<core::FaultCode>(f));
    if (name != "unknown") faults[std::to_string(f)] = name;
  }
  for (const auto& [bit, name] : core::kRigHealthBits) health[std::to_string(bit)] = name;
  return {{"state", states}, {"fault_code", faults}, {"rig_health_bits", health}};
}

json config_json(const config::Config& cfg) {
  json effective = json::object();
  for (const std::string& line : cfg.effective) {
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) effective[line.substr(0, eq)] = line.substr(eq + 3);
  }
  return {{"source", cfg.source.empty() ? "<built-in defaults>" : cfg.source},
          {"dt_s", cfg.simulator.dt_s},
          {"effective", effective}};
}

json parameters_json(const core::BicycleParameters& p) {
  json j = json::object();
  for (const auto& f : core::BicycleParameters::fields()) j[std::string(f.name)] = p.*(f.member);
  return j;
}

std::string action_detail(const core::TrialAction& a) {
  switch (a.kind) {
    case core::TrialActionKind::kSetSpeed: return fmt::format("speed_mps={}", a.speed_mps);
    case core::TrialActionKind::kReset:
      return a.has_x0 ? fmt::format("x0_deg={} {} {} {}", a.x0_deg[0], a.x0_deg[1], a.x0_deg[2], a.x0_deg[3])
                      : "x0_deg=configured";
    case core::TrialActionKind::kPerturb:
      return fmt::format("axis={};amplitude_Nm={};duration_cycles={};shape={}", core::to_string(a.axis),
                         a.amplitude_Nm, a.duration_cycles, core::to_string(a.shape));
  }
  return "";
}

json action_json(const core::TrialAction& a, double dt_s) {
  json j{{"cmd", core::to_string(a.kind)}, {"phase", a.phase}, {"offset_cycle", a.offset_cycle}};
  switch (a.kind) {
    case core::TrialActionKind::kSetSpeed: j["speed_mps"] = a.speed_mps; break;
    case core::TrialActionKind::kReset:
      if (a.has_x0) j["x0_deg"] = a.x0_deg;
      break;
    case core::TrialActionKind::kPerturb:
      j["kind"] = core::to_string(a.axis);
      j["amplitude_Nm"] = a.amplitude_Nm;
      j["duration_cycles"] = a.duration_cycles;
      j["duration_s"] = static_cast<double>(a.duration_cycles) * dt_s;
      j["shape"] = core::to_string(a.shape);
      break;
  }
  return j;
}

json protocol_json(const config::ProtocolFile& file, const core::TrialSchedule& schedule, double dt_s) {
  json phases = json::array();
  for (std::size_t i = 0; i < file.protocol.phases.size() && i < schedule.phase_start_cycles.size(); ++i) {
    const std::uint64_t start = schedule.phase_start_cycles[i];
    phases.push_back({{"name", file.protocol.phases[i].name},
                      {"offset_cycle", start},
                      {"start_s", static_cast<double>(start) * dt_s},
                      {"duration_s", file.protocol.phases[i].duration_s}});
  }
  return {{"path", file.path},
          {"name", file.protocol.name},
          {"description", file.protocol.description},
          {"seed", file.protocol.seed},
          {"total_cycles", schedule.total_cycles},
          {"duration_s", static_cast<double>(schedule.total_cycles) * dt_s},
          {"phases", phases},
          {"text", file.text}};
}

json run_header(const RunHeader& h, const config::Config& cfg, const config::ProtocolFile& file,
                const core::TrialSchedule& schedule) {
  return {{"format", "bikesim run folder 1"},
          {"kind", h.kind},
          {"rig", h.rig},
          {"subject", h.subject},
          {"build", build_json()},
          {"start_utc", utc_iso8601(h.start_realtime_ns)},
          {"start_cycle", h.start_cycle},
          {"time_base", h.time_base},
          {"config", config_json(cfg)},
          {"parameters", parameters_json(cfg.parameters)},
          {"protocol", protocol_json(file, schedule, cfg.simulator.dt_s)},
          {"codes", codes_json()},
          {"completed", false}};
}

}  // namespace bikesim::trial
