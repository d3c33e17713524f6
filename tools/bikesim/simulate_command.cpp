#include "simulate_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "bikesim/config/config.hpp"
#include "bikesim/core/kinematics.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/core/whipple_integrator.hpp"
#include "bikesim/ipc/csv_record_writer.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/sim/rider.hpp"
#include "bikesim/sim/virtual_rig.hpp"
#include "csv_pipeline.hpp"
#include "virtual_setup.hpp"

using bikesim::core::kRadPerDeg;

namespace bikesim::tools {

namespace {

constexpr double kMaxDuration_s = 86400.0;

}  // namespace

config::Config base_config(const SimulateOptions& o) {
  config::Config cfg =
      o.config_path.empty() ? config::parse_config("", "<defaults>") : config::load_config(o.config_path);
  const double speed = o.speed_mps.value_or(cfg.run.speed_mps);
  if (!std::isfinite(speed) || speed < 0.0 || speed > cfg.safety.speed_max_mps)
    throw std::invalid_argument(fmt::format("--speed {}: must be in [0, {}] m/s (safety.speed_max_mps)",
                                            speed, cfg.safety.speed_max_mps));
  const std::array<double, 4> x0 = o.x0_deg.value_or(cfg.run.initial_state_deg);
  if (o.dt_s) {
    if (!std::isfinite(*o.dt_s) || *o.dt_s < 1e-5 || *o.dt_s > 0.1)
      throw std::invalid_argument(fmt::format("--dt {}: must be in [1e-5, 0.1] s", *o.dt_s));
    cfg.simulator.dt_s = *o.dt_s;
    cfg.simulator.prime_steps = static_cast<int>(3.0 / *o.dt_s);
  }
  // At least one step, at most a day of virtual time.
  if (!std::isfinite(o.duration_s) || o.duration_s < cfg.simulator.dt_s || o.duration_s > kMaxDuration_s)
    throw std::invalid_argument(fmt::format("--duration {}: must be in [{} (one step), {}] s", o.duration_s,
                                            cfg.simulator.dt_s, kMaxDuration_s));
  // The same check as run.initial_state_deg of the config, for --rig none and --rig virtual alike.
  if (const std::string why = config::check_initial_state_deg(x0, cfg.safety); !why.empty())
    throw std::invalid_argument(fmt::format("--x0-deg {},{},{},{}: {}", x0[0], x0[1], x0[2], x0[3], why));
  cfg.run.speed_mps = speed;
  cfg.run.speed_source = config::SpeedSource::kFixed;
  cfg.run.initial_state_deg = x0;
  cfg.run.autostart = true;
  return cfg;
}

namespace {

core::CycleRecord whipple_record(const core::WhippleIntegrator& w, std::uint64_t k, double dt, double pitch) {
  core::CycleRecord r;
  const core::Vector5& x = w.x();
  r.t_s = core::cycle_time_s(k, dt);
  r.cycle = k;
  r.v_mps = w.speed_mps();
  r.psi_rad = x(core::kYaw);
  r.phi_rad = x(core::kRoll);
  r.delta_rad = x(core::kSteer);
  r.phidot_radps = x(core::kRollRate);
  r.deltadot_radps = x(core::kSteerRate);
  r.x_m = w.rear_contact().x_m;
  r.y_m = w.rear_contact().y_m;
  r.pitch_rad = pitch;
  r.delta_meas_rad = x(core::kSteer);  // no rig: the "measurement" is the model's own steer
  r.deltadot_cmd_radps = x(core::kSteerRate);
  r.state = static_cast<std::uint64_t>(core::RunState::kRunning);
  return r;
}

// --rig none: x_{k+1} = Ad x_k with zero input (Fig. 3b), until |phi| reaches safety.fall_roll_deg (FALLEN).
void simulate_whipple(const config::Config& cfg, std::uint64_t steps, CsvPipeline& csv,
                      std::string& final_state) {
  const double dt = cfg.simulator.dt_s;
  core::Vector5 x0;
  x0 << 0.0, cfg.run.initial_state_deg[0] * kRadPerDeg, cfg.run.initial_state_deg[1] * kRadPerDeg,
      cfg.run.initial_state_deg[2] * kRadPerDeg, cfg.run.initial_state_deg[3] * kRadPerDeg;
  core::WhippleIntegrator whipple(cfg.parameters, cfg.run.speed_mps, dt, x0);
  const core::PitchSolver pitch_solver(core::MooreGeometry::from_benchmark(cfg.parameters), 8, 1e-12);
  double pitch = cfg.parameters.lambda;
  const double fall_roll_rad = cfg.safety.fall_roll_deg * kRadPerDeg;
  for (std::uint64_t k = 0; k <= steps; ++k) {
    if (k > 0) whipple.step();
    const auto p = pitch_solver.solve(whipple.x()(core::kRoll), whipple.x()(core::kSteer), pitch);
    if (p.converged) pitch = p.pitch_rad;
    core::CycleRecord r = whipple_record(whipple, k, dt, pitch);
    // As the loop does (safety.fall_roll_deg): beyond it the linearized model means nothing, so the run ends
    // FALLEN.
    const bool fallen = !(std::abs(r.phi_rad) < fall_roll_rad);
    if (fallen) r.state = static_cast<std::uint64_t>(core::RunState::kFallen);
    if (!csv.write(r)) break;
    if (fallen) {
      final_state = "FALLEN";
      break;
    }
  }
}

// --rig virtual: the daemon's Controller against the VirtualRig, one cycle per dt of virtual time.
// The rig (and its rider, torque script included) is built before the output is opened: a bad --rider leaves
// no file.
std::unique_ptr<sim::VirtualRig> prepare_virtual_rig(config::Config& cfg, const SimulateOptions& o) {
  RiderOptions ro;
  ro.rider = o.rider;
  ro.torque_script = o.torque_script;
  ro.torque_column = o.torque_column;
  ro.seed = o.seed;
  configure_virtual_rig(cfg, ro);
  return make_started_virtual_rig(cfg);
}

void simulate_virtual(const config::Config& cfg, sim::VirtualRig& rig, std::uint64_t steps, CsvPipeline& csv,
                      std::string& final_state) {
  loop::Controller controller(loop::controller_config(cfg), rig);
  controller.begin();  // the virtual drive enables at the first cycle's read()
  // Row 0 is the initial state, as in --rig none; then one row per cycle.
  core::CycleRecord first = controller.record();
  first.state =
      static_cast<std::uint64_t>(cfg.run.autostart ? core::RunState::kRunning : core::RunState::kReady);
  const core::Vector5& x0 = controller.initial_state();
  first.phi_rad = x0(core::kRoll);
  first.delta_rad = x0(core::kSteer);
  first.phidot_radps = x0(core::kRollRate);
  first.deltadot_radps = x0(core::kSteerRate);
  first.v_mps = cfg.run.speed_mps;
  first.pitch_rad = cfg.parameters.lambda;
  csv.write(first);
  for (std::uint64_t k = 1; k <= steps; ++k) {
    loop::CycleTiming t;
    t.cycle = k;
    // Recording goes on after FALLEN/FAULT: the held handlebars after a fall are part of the experiment.
    if (!csv.write(controller.cycle(t))) break;
  }
  rig.stop();
  final_state = std::string(core::to_string(controller.state()));
  if (controller.state() == core::RunState::kFault)
    final_state += fmt::format(" ({})", core::to_string(controller.fault_code()));
}

}  // namespace

std::array<double, 4> parse_x0_deg(const std::string& text) {
  std::array<double, 4> x{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf%c", &x[0], &x[1], &x[2], &x[3], &tail) != 4 ||
      !std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]) || !std::isfinite(x[3])) {
    throw std::invalid_argument(
        fmt::format("--x0-deg '{}': expected four numbers PHI,DELTA,PHIDOT,DELTADOT in deg and deg/s, e.g. "
                    "22.72,13.15,29.94,42.86",
                    text));
  }
  return x;
}

int run_simulate(const SimulateOptions& o) {
  if (o.rig != "none" && o.rig != "virtual")
    throw std::invalid_argument(fmt::format("--rig '{}': must be none or virtual", o.rig));
  if (o.out_path.empty() && !o.no_csv)
    throw std::invalid_argument("--out FILE.csv is required (or --no-csv)");
  if (!o.out_path.empty() && o.no_csv) throw std::invalid_argument("--no-csv and --out exclude each other");
  if (o.rig == "none" && !o.virtual_only_given.empty())
    throw std::invalid_argument(
        fmt::format("{}: only with --rig virtual (--rig none runs the Whipple model alone, "
                    "without a rig or a rider)",
                    o.virtual_only_given.front()));
  config::Config cfg = base_config(o);
  const auto steps = static_cast<std::uint64_t>(std::llround(o.duration_s / cfg.simulator.dt_s));

  std::unique_ptr<sim::VirtualRig> rig = o.rig == "virtual" ? prepare_virtual_rig(cfg, o) : nullptr;

  ipc::CsvRecordWriter csv;
  if (o.no_csv) {
    csv.open_discard();
  } else if (auto opened = csv.open(o.out_path, ipc::CsvOpenOptions{o.force}); !opened) {
    if (opened.error().code == ipc::ErrorCode::kExists)
      throw std::invalid_argument("--out " + opened.error().message);
    throw std::runtime_error(opened.error().message);
  }
  const auto started = std::chrono::steady_clock::now();
  std::string final_state = "RUNNING";
  CsvPipeline pipeline(std::move(csv));
  if (rig) {
    simulate_virtual(cfg, *rig, steps, pipeline, final_state);
  } else {
    simulate_whipple(cfg, steps, pipeline, final_state);
  }
  if (auto closed = pipeline.finish(); !closed) throw std::runtime_error(closed.error().message);
  const std::size_t rows = pipeline.rows();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!o.quiet) {
    std::fprintf(stderr,
                 "bikesim simulate: %zu samples (%.3f s of virtual time, rig %s) written to %s in %.3f s "
                 "(%.0fx real time); final state %s\n",
                 rows, static_cast<double>(rows > 0 ? rows - 1 : 0) * cfg.simulator.dt_s, o.rig.c_str(),
                 o.no_csv ? "nothing (--no-csv)" : o.out_path.c_str(), wall_s,
                 static_cast<double>(rows > 0 ? rows - 1 : 0) * cfg.simulator.dt_s / std::max(wall_s, 1e-9),
                 final_state.c_str());
  }
  return 0;
}

}  // namespace bikesim::tools
