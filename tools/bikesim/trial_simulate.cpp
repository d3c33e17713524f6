#include "trial_simulate.hpp"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "bikesim/config/protocol_file.hpp"
#include "bikesim/ipc/clock.hpp"
#include "bikesim/ipc/command_table.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/trial/run_metadata.hpp"
#include "bikesim/trial/trial_command.hpp"
#include "simulate_command.hpp"

namespace bikesim::tools {

namespace {

// The sweep's speed: every phase runs at it (profiles replaced by the set-point).
void override_speed(core::TrialProtocol& p, double v) {
  for (auto& phase : p.phases) {
    phase.speed_mps = v;
    phase.speed_profile.clear();
  }
}

nlohmann::json rider_json(const config::Config& cfg, const RiderOptions& o) {
  nlohmann::json j{{"model", o.rider}, {"rig_noise_seed", cfg.virtual_rig.seed}};
  using K = sim::RiderConfig::Kind;
  if (cfg.virtual_rig.rider.kind == K::kBalance) j["delay_s"] = cfg.virtual_rig.rider.balance_delay_s;
  if (cfg.virtual_rig.rider.kind == K::kTorqueScript) j["script"] = o.torque_script;
  return j;
}

}  // namespace

PreparedTrial prepare_trial(const TrialSimOptions& o) {
  config::ProtocolFile protocol = config::load_protocol(o.protocol_path);
  if (o.protocol_seed) protocol.protocol.seed = *o.protocol_seed;
  if (o.speed_mps) override_speed(protocol.protocol, *o.speed_mps);

  SimulateOptions base;
  base.config_path = o.config_path;
  base.x0_deg = o.x0_deg;
  const config::Config defaults = base_config(base);
  const core::TrialSchedule schedule = config::schedule_protocol(protocol, defaults);
  // The run starts at the first phase's speed (the Kalman covariance is primed there).
  for (const auto& a : schedule.actions)
    if (a.offset_cycle == 0 && a.kind == core::TrialActionKind::kSetSpeed) base.speed_mps = a.speed_mps;
  config::Config cfg = base_config(base);
  configure_virtual_rig(cfg, o.rider);
  return {std::move(cfg), std::move(protocol), schedule};
}

TrialSimResult run_trial_offline(const TrialSimOptions& o) { return run_prepared_trial(prepare_trial(o), o); }

TrialSimResult run_prepared_trial(const PreparedTrial& trial, const TrialSimOptions& o) {
  const config::Config& cfg = trial.cfg;
  const config::ProtocolFile& protocol = trial.protocol;
  const core::TrialSchedule& schedule = trial.schedule;
  auto rig = make_started_virtual_rig(cfg);
  auto folder = ipc::RunFolder::create(o.out_dir, o.force);
  if (!folder) {
    if (folder.error().code == ipc::ErrorCode::kExists ||
        folder.error().code == ipc::ErrorCode::kInvalidArgument)
      throw std::invalid_argument("--out " + folder.error().message);
    throw std::runtime_error(folder.error().message);
  }
  const double dt = cfg.simulator.dt_s;
  const std::uint64_t first_cycle = 1;  // cycle 0 is the initial state; the trial's first computed cycle is 1
  trial::TrialRecorder recorder(std::move(folder.value()), schedule, first_cycle, dt);
  const std::uint64_t start_ns = ipc::realtime_ns();
  nlohmann::json run =
      trial::run_header({"offline", "virtual", o.subject, start_ns, first_cycle,
                         "virtual time: t_s = cycle * dt_s; start_utc is the wall clock at the start"},
                        cfg, protocol, schedule);
  run["rider"] = rider_json(cfg, o.rider);
  if (auto r = recorder.folder().write_run_json(run); !r) throw std::runtime_error(r.error().message);

  loop::Controller controller(loop::controller_config(cfg), *rig);
  controller.begin();
  std::size_t next = 0;
  std::uint64_t seq = 0;
  bool write_ok = true;
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < schedule.total_cycles && write_ok; ++k) {
    const std::uint64_t cycle = first_cycle + k;
    for (; next < schedule.actions.size() && schedule.actions[next].offset_cycle == k; ++next) {
      const core::TrialAction& a = schedule.actions[next];
      ipc::ControlCommand command = trial::command_for(a, dt);
      command.seq = ++seq;
      // The Controller's own outcome (its state x command table, docs/design.md §15), as the loop replies.
      const ipc::CommandOutcome outcome = controller.apply(command);
      const bool applied = outcome.kind == ipc::OutcomeKind::kApplied;
      const std::string why =
          outcome.kind == ipc::OutcomeKind::kRejected ? std::string(ipc::to_string(outcome.reason)) : "";
      const std::string verdict(ipc::to_string(outcome.kind));
      recorder.command({a, cycle, applied ? std::optional(cycle) : std::nullopt, verdict, why, seq});
    }
    loop::CycleTiming t;
    t.cycle = cycle;
    write_ok = recorder.record(controller.cycle(t));
  }
  rig->stop();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  run["completed"] = write_ok;
  run["end_reason"] = write_ok ? "protocol completed" : "cycles.csv could not be written";
  run["end_utc"] = trial::utc_iso8601(ipc::realtime_ns());
  run["wall_time_s"] = wall_s;
  TrialSimResult result{recorder.stats(), std::string(core::to_string(controller.state())), o.out_dir};
  if (auto r = recorder.finish(run, 0); !r) throw std::runtime_error(r.error().message);
  if (!o.quiet) {
    std::fprintf(stderr,
                 "bikesim simulate: protocol %s: %llu cycles (%.3f s of virtual time) in %s in %.3f s; final "
                 "state %s\n",
                 protocol.protocol.name.c_str(), static_cast<unsigned long long>(result.stats.rows),
                 static_cast<double>(schedule.total_cycles) * dt, o.out_dir.c_str(), wall_s,
                 result.final_state.c_str());
  }
  return result;
}

}  // namespace bikesim::tools
