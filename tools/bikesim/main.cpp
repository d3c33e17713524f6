// bikesim: the offline tool. `model` prints the Whipple model of a parameter set; `simulate` runs it (alone
// or against the virtual rig with the daemon's own loop code) and writes a recording CSV.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "bikesim/config/config_error.hpp"
#include "bikesim/config/protocol_file.hpp"
#include "bikesim/platform/version.hpp"
#include "bikesim/tools/stdout_check.hpp"
#include "model_command.hpp"
#include "simulate_command.hpp"
#include "sweep_command.hpp"
#include "trial_simulate.hpp"

namespace {

// `bikesim simulate`'s options as parsed: the values and which were given (some only count when given).
struct SimulateCli {
  CLI::App* command = nullptr;
  bikesim::tools::SimulateOptions sim;
  std::string x0_text;
  double speed = 0.0;
  std::vector<std::string> rider = {"hands-off"};
  double dt = 0.0;
  unsigned long long seed = 0;
  std::string protocol_path, subject = "virtual";
  std::uint64_t protocol_seed = 0;
  CLI::Option *rig_opt = nullptr, *rider_opt = nullptr, *column_opt = nullptr, *speed_opt = nullptr,
              *x0_opt = nullptr, *dt_opt = nullptr, *seed_opt = nullptr, *protocol_opt = nullptr,
              *pseed_opt = nullptr;
};

// bikesim simulate --protocol: the virtual rig only; speeds come from the protocol.
int run_protocol(const bikesim::tools::SimulateOptions& sim, const std::vector<std::string>& rider,
                 const std::string& protocol_path, const std::string& subject,
                 std::optional<std::uint64_t> protocol_seed, std::optional<unsigned long long> seed,
                 bool rig_given, bool speed_or_dt_given) {
  if (rig_given && sim.rig != "virtual")
    throw std::invalid_argument("--protocol runs on the virtual rig: --rig must be virtual (or left out)");
  if (speed_or_dt_given)
    throw std::invalid_argument(
        "--protocol: the protocol sets the speeds and the loop period comes from --config; "
        "--speed and --dt are not allowed with it");
  bikesim::tools::TrialSimOptions t;
  t.protocol_path = protocol_path;
  t.config_path = sim.config_path;
  t.out_dir = sim.out_path;
  t.subject = subject;
  t.rider.rider = rider.at(0);
  if (rider.size() > 1) t.rider.torque_script = rider[1];
  t.rider.torque_column = sim.torque_column;
  t.rider.seed = seed;
  t.protocol_seed = protocol_seed;
  t.x0_deg = sim.x0_deg;
  t.force = sim.force;
  t.quiet = sim.quiet;
  (void)bikesim::tools::run_trial_offline(t);
  return 0;
}

CLI::App* add_model_command(CLI::App& app, bikesim::tools::ModelOptions& model) {
  auto* model_cmd =
      app.add_subcommand("model", "print M, C1, K0, K2, the eigenvalues per speed, v_weave and v_capsize");
  model_cmd->add_option("--config", model.config_path,
                        "TOML file with a [model.parameters] table (default: benchmark)");
  model_cmd->add_option("--speeds", model.speeds, "speed range A:B:STEP in m/s")->capture_default_str();
  model_cmd->add_flag("--json", model.json, "machine-readable output");
  return model_cmd;
}

void add_simulate_command(CLI::App& app, SimulateCli& c) {
  auto& sim = c.sim;
  auto* sim_cmd = c.command = app.add_subcommand(
      "simulate",
      "simulate from an initial state and write one CSV row per step (columns: docs/design.md §10).\n"
      "Example (the paper's Fig. 3b): bikesim simulate --rig none --speed 5 --x0-deg 22.72,13.15,29.94,42.86 "
      "--duration 3 --out fig3b.csv");
  c.rig_opt = sim_cmd
                  ->add_option("--rig", sim.rig,
                               "none: the Whipple model alone; virtual: the daemon's loop on the virtual rig")
                  ->capture_default_str();
  c.rider_opt =
      sim_cmd->add_option("--rider", c.rider, "virtual rig only: hands-off | torque-script FILE | balance")
          ->expected(1, 2);
  c.column_opt = sim_cmd->add_option("--torque-column", sim.torque_column,
                                     "torque-script column (default T_Nm, else T_delta_Nm)");
  sim_cmd->add_option("--config", sim.config_path, "base TOML configuration (parameters, rig, limits)");
  c.speed_opt =
      sim_cmd->add_option("--speed", c.speed, "forward speed v in m/s (default: run.speed_mps = 5)");
  c.x0_opt = sim_cmd->add_option(
      "--x0-deg", c.x0_text,
      "initial PHI,DELTA,PHIDOT,DELTADOT in deg and deg/s (default: run.initial_state_deg)");
  sim_cmd->add_option("--duration", sim.duration_s, "simulated time in s")->capture_default_str();
  c.dt_opt = sim_cmd->add_option("--dt", c.dt, "step in s (default: the loop period, 0.001)");
  c.seed_opt = sim_cmd->add_option("--seed", c.seed, "virtual rig noise seed");
  sim_cmd->add_option("--out", sim.out_path, "output CSV file ('-' = stdout); with --protocol a run folder");
  sim_cmd->add_flag("--no-csv", sim.no_csv, "write nothing (benchmarks: the loop without the CSV)");
  sim_cmd->add_flag("--quiet", sim.quiet, "no summary line on stderr");
  sim_cmd->add_flag("--force", sim.force, "replace an existing --out file or run folder");
  c.protocol_opt = sim_cmd->add_option("--protocol", c.protocol_path,
                                       "run a trial protocol (docs/protocols.md) on the virtual rig; --out "
                                       "is then a run folder (docs/run-folder.md)");
  sim_cmd->add_option("--subject", c.subject, "--protocol: subject id for run.json")->capture_default_str();
  c.pseed_opt = sim_cmd->add_option("--protocol-seed", c.protocol_seed,
                                    "--protocol: seed of the random pulses (default [protocol].seed)");
}

CLI::App* add_sweep_command(CLI::App& app, bikesim::tools::SweepOptions& sweep) {
  auto* sweep_cmd =
      app.add_subcommand("sweep",
                         "run a trial protocol over a grid (speeds x parameter files x seeds x riders) on "
                         "all cores: one run folder per "
                         "point in DIR and DIR/summary.csv.\n"
                         "Example: bikesim sweep --protocol config/protocols/roll-perturbation-3-speeds.toml "
                         "--speeds 3,4,5 --seeds 1,2 "
                         "--riders balance --out sweep1");
  sweep_cmd->add_option("--protocol", sweep.protocol_path, "trial protocol (docs/protocols.md)")->required();
  sweep_cmd->add_option("--out", sweep.out_dir, "output folder (refused if it exists, unless --force)")
      ->required();
  sweep_cmd->add_option("--speeds", sweep.speeds_mps, "speeds in m/s; each replaces every phase's speed")
      ->delimiter(',');
  sweep_cmd
      ->add_option("--configs", sweep.config_paths, "configuration / parameter files ([model.parameters])")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  sweep_cmd->add_option("--seeds", sweep.seeds, "seeds: the protocol's random pulses and the rig's noise")
      ->delimiter(',');
  sweep_cmd->add_option("--riders", sweep.riders, "rider models: hands-off, balance")->delimiter(',');
  sweep_cmd->add_option("--rider-delays-s", sweep.rider_delays_s, "balance rider delays in s")
      ->delimiter(',');
  sweep_cmd->add_option("--jobs", sweep.jobs, "parallel runs (default: every core)");
  sweep_cmd->add_flag("--force", sweep.force, "replace an existing output folder");
  sweep_cmd->add_flag("--quiet", sweep.quiet, "no progress lines on stderr");
  return sweep_cmd;
}

// `bikesim simulate` without --protocol: the given options over the configuration's defaults.
int run_simulate(SimulateCli& c) {
  auto& sim = c.sim;
  if (*c.speed_opt) sim.speed_mps = c.speed;
  sim.rider = c.rider.at(0);
  if (c.rider.size() > 1) sim.torque_script = c.rider[1];
  if (*c.dt_opt) sim.dt_s = c.dt;
  if (*c.seed_opt) sim.seed = c.seed;
  if (*c.rider_opt) sim.virtual_only_given.push_back("--rider");
  if (*c.column_opt) sim.virtual_only_given.push_back("--torque-column");
  if (*c.seed_opt) sim.virtual_only_given.push_back("--seed");
  return bikesim::tools::finish_stdout("bikesim", bikesim::tools::run_simulate(sim));
}

int run_simulate_command(SimulateCli& c) {
  if (*c.x0_opt) c.sim.x0_deg = bikesim::tools::parse_x0_deg(c.x0_text);
  if (*c.protocol_opt) {
    return run_protocol(c.sim, c.rider, c.protocol_path, c.subject,
                        *c.pseed_opt ? std::optional(c.protocol_seed) : std::nullopt,
                        *c.seed_opt ? std::optional(c.seed) : std::nullopt, bool(*c.rig_opt),
                        bool(*c.speed_opt) || bool(*c.dt_opt));
  }
  return run_simulate(c);
}

// The exception of a failed command -> its message on stderr and bikesim's exit code.
int exit_code_of_current_exception() {
  try {
    throw;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bikesim: %s\n", e.what());
    return 2;
  } catch (const bikesim::config::ProtocolFileError& e) {
    std::fprintf(stderr, "bikesim: bad protocol: %s\n", e.what());
    return 2;
  } catch (const bikesim::config::ConfigError& e) {
    std::fprintf(stderr, "bikesim: bad configuration: %s\n", e.what());
    return bikesim::config::kExitConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bikesim: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bikesim: the Whipple bicycle model of bikesim, offline.\n"
      "  bikesim model      matrices, eigenvalues per speed, weave and capsize speeds\n"
      "  bikesim simulate   a run of the model alone (--rig none) or closed through the virtual rig "
      "(--rig virtual), to CSV, or a trial protocol (--protocol) to a run folder\n"
      "  bikesim sweep      a trial protocol over a grid of speeds, parameter files, seeds and riders",
      "bikesim"};
  app.require_subcommand(1);
  bikesim::tools::ModelOptions model;
  auto* model_cmd = add_model_command(app, model);
  SimulateCli simulate;
  add_simulate_command(app, simulate);
  bikesim::tools::SweepOptions sweep;
  auto* sweep_cmd = add_sweep_command(app, sweep);

  app.set_version_flag("--version", bikesim::platform::version_text("bikesim"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return bikesim::tools::finish_stdout("bikesim", app.exit(e) == 0 ? 0 : 2);
  }
  try {
    if (*model_cmd) return bikesim::tools::finish_stdout("bikesim", bikesim::tools::run_model(model));
    if (*sweep_cmd) return bikesim::tools::finish_stdout("bikesim", bikesim::tools::run_sweep(sweep));
    return run_simulate_command(simulate);
  } catch (...) {
    return exit_code_of_current_exception();
  }
}
