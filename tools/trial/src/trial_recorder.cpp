#include "bikesim/trial/trial_recorder.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bikesim/core/run_state.hpp"
#include "bikesim/trial/run_metadata.hpp"

namespace bikesim::trial {

using nlohmann::json;

TrialRecorder::TrialRecorder(ipc::RunFolder folder, const core::TrialSchedule& schedule,
                             std::uint64_t first_cycle, double dt_s)
    : folder_(std::move(folder)), schedule_(schedule), first_cycle_(first_cycle), dt_s_(dt_s) {}

bool TrialRecorder::record(const core::CycleRecord& r) {
  if (stats_.rows == 0) stats_.first_cycle = r.cycle;
  stats_.last_cycle = r.cycle;
  ++stats_.rows;
  stats_.sum_phi2 += r.phi_rad * r.phi_rad;
  stats_.sum_delta2 += r.delta_rad * r.delta_rad;
  stats_.max_abs_phi_rad = std::max(stats_.max_abs_phi_rad, std::abs(r.phi_rad));
  if (!stats_.fallen_at_s && r.state == static_cast<std::uint64_t>(core::RunState::kFallen))
    stats_.fallen_at_s = static_cast<double>(r.cycle - first_cycle_) * dt_s_;
  stats_.final_state = r.state;
  stats_.final_fault = r.fault_code;
  tracker_.observe(r, folder_.events());
  return folder_.cycles().write(r);
}

json TrialRecorder::commands_json() const {
  json out = json::array();
  for (const CommandOutcome& c : commands_) {
    json j = action_json(c.action, dt_s_);
    j["requested_cycle"] = c.requested_cycle;
    j["applied_cycle"] = c.applied_cycle ? json(*c.applied_cycle) : json(nullptr);
    j["outcome"] = c.outcome;
    if (!c.reason.empty()) j["reason"] = c.reason;
    j["seq"] = c.seq;
    out.push_back(j);
  }
  return out;
}

json TrialRecorder::markers_json() const {
  json out = json::array();
  for (const auto& m : schedule_.markers) {
    const std::uint64_t cycle = first_cycle_ + m.offset_cycle;
    out.push_back({{"name", m.name},
                   {"cycle", cycle},
                   {"t_s", core::cycle_time_s(cycle, dt_s_)},
                   {"trial_t_s", static_cast<double>(m.offset_cycle) * dt_s_}});
  }
  return out;
}

ipc::Result<void> TrialRecorder::finish(json run, std::uint64_t lost_samples) {
  for (const auto& m : schedule_.markers) {
    const std::uint64_t cycle = first_cycle_ + m.offset_cycle;
    folder_.add_event({cycle, core::cycle_time_s(cycle, dt_s_), "marker", m.name,
                       fmt::format("trial_t_s={}", static_cast<double>(m.offset_cycle) * dt_s_)});
  }
  for (const CommandOutcome& c : commands_) {
    const std::uint64_t cycle = c.applied_cycle.value_or(c.requested_cycle);
    const bool pulse = c.action.kind == core::TrialActionKind::kPerturb;
    std::string detail =
        action_detail(c.action) + fmt::format(";requested_cycle={};outcome={}", c.requested_cycle, c.outcome);
    if (!c.reason.empty()) detail += ";reason=" + c.reason;
    folder_.add_event({cycle, core::cycle_time_s(cycle, dt_s_), pulse ? "perturbation" : "command",
                       pulse ? core::to_string(c.action.axis) : core::to_string(c.action.kind), detail});
  }
  auto closed = folder_.cycles().close();
  run["commands"] = commands_json();
  run["markers"] = markers_json();
  run["recording"] = {{"rows", stats_.rows},
                      {"first_cycle", stats_.rows ? json(stats_.first_cycle) : json(nullptr)},
                      {"last_cycle", stats_.rows ? json(stats_.last_cycle) : json(nullptr)},
                      {"lost_samples", lost_samples},
                      {"final_state", core::to_string(static_cast<core::RunState>(stats_.final_state))},
                      {"final_fault", core::to_string(static_cast<core::FaultCode>(stats_.final_fault))}};
  run["lost_samples"] = lost_samples;
  if (!closed) {
    run["completed"] = false;
    run["end_reason"] = "cycles.csv: " + closed.error().message;
  }
  if (auto r = folder_.write_events(); !r) return r;
  if (auto r = folder_.write_run_json(run); !r) return r;
  return closed;
}

}  // namespace bikesim::trial
