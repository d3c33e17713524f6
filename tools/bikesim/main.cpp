// bikesim: the offline tool. `model` prints the Whipple model of a parameter set; `simulate` runs it (alone or
// against the virtual rig with the daemon's own loop code) and writes a recording CSV.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>

#include "bikesim/config/config_error.hpp"
#include "bikesim/tools/stdout_check.hpp"
#include "model_command.hpp"
#include "simulate_command.hpp"
#include "bikesim/platform/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"bikesim: the Whipple bicycle model of bikesim, offline.\n"
               "  bikesim model      matrices, eigenvalues per speed, weave and capsize speeds\n"
               "  bikesim simulate   a run of the model alone (--rig none) or closed through the virtual rig "
               "(--rig virtual), to CSV",
               "bikesim"};
  app.require_subcommand(1);

  bikesim::tools::ModelOptions model;
  auto* model_cmd = app.add_subcommand("model", "print M, C1, K0, K2, the eigenvalues per speed, v_weave and v_capsize");
  model_cmd->add_option("--config", model.config_path, "TOML file with a [model.parameters] table (default: benchmark)");
  model_cmd->add_option("--speeds", model.speeds, "speed range A:B:STEP in m/s")->capture_default_str();
  model_cmd->add_flag("--json", model.json, "machine-readable output");

  bikesim::tools::SimulateOptions sim;
  std::string x0_text;
  double speed = 0.0;
  std::vector<std::string> rider = {"hands-off"};
  double dt = 0.0;
  unsigned long long seed = 0;
  auto* sim_cmd = app.add_subcommand(
      "simulate",
      "simulate from an initial state and write one CSV row per step (columns: docs/design.md §10).\n"
      "Example (the paper's Fig. 3b): bikesim simulate --rig none --speed 5 --x0-deg 22.72,13.15,29.94,42.86 "
      "--duration 3 --out fig3b.csv");
  sim_cmd->add_option("--rig", sim.rig, "none: the Whipple model alone; virtual: the daemon's loop on the virtual rig")
      ->capture_default_str();
  auto* rider_opt = sim_cmd->add_option("--rider", rider, "virtual rig only: hands-off | torque-script FILE | balance")
      ->expected(1, 2);
  auto* column_opt = sim_cmd->add_option("--torque-column", sim.torque_column, "torque-script column (default T_Nm, else T_delta_Nm)");
  sim_cmd->add_option("--config", sim.config_path, "base TOML configuration (parameters, rig, limits)");
  auto* speed_opt = sim_cmd->add_option("--speed", speed, "forward speed v in m/s (default: run.speed_mps = 5)");
  auto* x0_opt = sim_cmd->add_option("--x0-deg", x0_text,
                                     "initial PHI,DELTA,PHIDOT,DELTADOT in deg and deg/s (default: run.initial_state_deg)");
  sim_cmd->add_option("--duration", sim.duration_s, "simulated time in s")->capture_default_str();
  auto* dt_opt = sim_cmd->add_option("--dt", dt, "step in s (default: the loop period, 0.001)");
  auto* seed_opt = sim_cmd->add_option("--seed", seed, "virtual rig noise seed");
  sim_cmd->add_option("--out", sim.out_path, "output CSV file ('-' = stdout)")->required();
  sim_cmd->add_flag("--quiet", sim.quiet, "no summary line on stderr");

  app.set_version_flag("--version", bikesim::platform::version_text("bikesim"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return bikesim::tools::finish_stdout("bikesim", app.exit(e) == 0 ? 0 : 2);
  }
  try {
    if (*model_cmd) return bikesim::tools::finish_stdout("bikesim", bikesim::tools::run_model(model));
    if (*x0_opt) sim.x0_deg = bikesim::tools::parse_x0_deg(x0_text);
    if (*speed_opt) sim.speed_mps = speed;
    sim.rider = rider.at(0);
    if (rider.size() > 1) sim.torque_script = rider[1];
    if (*dt_opt) sim.dt_s = dt;
    if (*seed_opt) sim.seed = seed;
    if (*rider_opt) sim.virtual_only_given.push_back("--rider");
    if (*column_opt) sim.virtual_only_given.push_back("--torque-column");
    if (*seed_opt) sim.virtual_only_given.push_back("--seed");
    return bikesim::tools::finish_stdout("bikesim", bikesim::tools::run_simulate(sim));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bikesim: %s\n", e.what());
    return 2;
  } catch (const bikesim::config::ConfigError& e) {
    std::fprintf(stderr, "bikesim: bad configuration: %s\n", e.what());
    return bikesim::config::kExitConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bikesim: %s\n", e.what());
    return 1;
  }
}
