#pragma once
// `bikesim simulate`: the Whipple model alone (--rig none, the paper's Fig. 3b) or the daemon's loop code
// against the virtual rig in virtual time (--rig virtual, Fig. 3a), as fast as the CPU allows; writes the CSV
// of docs/design.md §10.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "bikesim/config/config.hpp"

namespace bikesim::tools {

struct SimulateOptions {
  std::string rig = "none";         // none | virtual
  std::string rider = "hands-off";  // hands-off | torque-script | balance (virtual rig only)
  std::string torque_script;        // CSV for the torque-script rider
  std::string torque_column;        // column of that CSV (default T_Nm, else T_delta_Nm)
  std::string config_path;          // optional base configuration (parameters, rig, limits)
  std::optional<double> speed_mps;  // default: the config's run.speed_mps (5 m/s)
  std::optional<std::array<double, 4>>
      x0_deg;  // phi, delta, phidot, deltadot; default: run.initial_state_deg
  double duration_s = 3.0;
  std::optional<double> dt_s;              // default: the config's loop period (1 ms)
  std::optional<unsigned long long> seed;  // virtual rig noise seed
  std::string out_path;
  bool quiet = false;
  bool force = false;   // replace an existing --out file
  bool no_csv = false;  // run without writing (benchmarks)
  // Options of the virtual rig given on the command line (--rider, --torque-column, --seed): refused with
  // --rig none, which has no rig and no rider.
  std::vector<std::string> virtual_only_given;
};

// Throws std::invalid_argument for bad options (the caller exits 2).
int run_simulate(const SimulateOptions& options);

// The configuration of an offline run: --config (or the defaults), --speed, --x0-deg, --duration, --dt
// checked and applied; speed source fixed, autostart. Throws std::invalid_argument naming the option.
[[nodiscard]] config::Config base_config(const SimulateOptions& options);

// "a,b,c,d" -> four finite numbers; throws std::invalid_argument naming the input.
std::array<double, 4> parse_x0_deg(const std::string& text);

}  // namespace bikesim::tools
