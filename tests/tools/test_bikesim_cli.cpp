// The offline tool `bikesim` as a user runs it: model output (text and JSON), simulate --rig none|virtual to
// CSV, the comparison with the real rig's log of the paper's Fig. 3a, and clear errors with exit code 2 for
// bad arguments.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bikesim/config/config.hpp"
#include "bikesim/core/state_space.hpp"
#include "bikesim/core/units.hpp"
#include "child_process.hpp"
#include "csv_table.hpp"
#include "reference_data.hpp"

using bikesim::core::kRadPerDeg;

using namespace bikesim::test;
using namespace std::chrono_literals;

namespace {

const std::string kBikesim = std::string(BIKESIM_BINARY_DIR) + "/tools/bikesim/bikesim";
const std::string kRef = BIKESIM_REFERENCE_DIR;

using Run = ProgramRun;

Run run(std::vector<std::string> args) {
  args.insert(args.begin(), kBikesim);
  return run_program(args, 120s, "bikesim-cli");
}

// RMS difference of a column of our CSV (rad) against a column of the rig log (deg), over the log's 3 s.
double rms_vs_log_deg(const CsvTable& ours, const std::string& column, const CsvTable& log,
                      const std::string& log_col) {
  const std::size_t n = std::min(ours.rows.size(), log.rows.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    sum += std::pow(ours.at(i, column) / kRadPerDeg - log.at(i, log_col), 2);
  return std::sqrt(sum / static_cast<double>(n));
}

TEST_CASE("bikesim model --json has the documented shape and the published critical speeds (g = 9.81)") {
  const Run r = run({"model", "--json", "--speeds", "0:10:0.5"});
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.output);
  CHECK(j["g"] == 9.81);
  CHECK(j["matrices"]["M"][0][0].get<double>() == doctest::Approx(80.81722).epsilon(1e-12));
  CHECK(j["speeds"].size() == 21);
  CHECK(j["speeds"][10]["v"] == 5.0);
  CHECK(j["speeds"][10]["eigenvalues"].size() == 4);
  const auto& ref = benchmark_json()["critical_speeds"];
  CHECK(std::abs(j["weave_speed_mps"].get<double>() - ref["v_w_weave_speed_mps"].get<double>()) < 1e-9);
  CHECK(std::abs(j["capsize_speed_mps"].get<double>() - ref["v_c_capsize_speed_mps"].get<double>()) < 1e-9);
  const Run text = run({"model"});
  CHECK(text.status == 0);
  CHECK(text.output.find("weave speed") != std::string::npos);
}

TEST_CASE(
    "bikesim simulate --rig none: the Whipple model alone from the Fig. 3 x0 (3 s, 3001 rows, decaying)") {
  const std::string out = "/tmp/" + unique_name("fig3b") + ".csv";
  const Run r = run({"simulate", "--rig", "none", "--speed", "5", "--x0-deg", "22.72,13.15,29.94,42.86",
                     "--duration", "3", "--out", out});
  REQUIRE(r.status == 0);
  CHECK(r.output.find(out) != std::string::npos);  // it says where the CSV went
  const CsvTable t = read_csv(out);
  CHECK(t.header.size() >= 19);
  CHECK(t.header[0] == "t_s");
  CHECK(t.header[18] == "compute_us");
  REQUIRE(t.rows.size() == 3001);
  CHECK(t.at(0, "phi_rad") == doctest::Approx(22.72 * kRadPerDeg));
  CHECK(t.at(3000, "t_s") == doctest::Approx(3.0));
  CHECK(std::abs(t.at(3000, "phi_rad")) < 0.5 * t.at(0, "phi_rad"));
  // Pitch is filled: near the upright value lambda = pi/10 (benchmark.json -> pitch), varying with roll and
  // steer.
  CHECK(std::abs(t.at(0, "pitch_rad") - 0.3141592653589793) < 2.0 * kRadPerDeg);
  CHECK(t.at(0, "pitch_rad") != 0.3141592653589793);
  CHECK(std::abs(t.at(3000, "pitch_rad") - 0.3141592653589793) <
        std::abs(t.at(0, "pitch_rad") - 0.3141592653589793));
  std::remove(out.c_str());
}

struct Fig3aRms {
  double phi_deg, delta_deg;
};

// One 3 s Fig. 3a run of `bikesim simulate` (extra arguments: the config or x0), RMS against the rig's log.
Fig3aRms fig3a_vs_log(const CsvTable& log, std::vector<std::string> extra, const std::string& replay,
                      const std::string& name) {
  const std::string out = "/tmp/" + unique_name(name) + ".csv";
  std::vector<std::string> args = {"simulate", "--duration", "3", "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  if (!replay.empty()) {  // "T_delta_Nm" of the log, or a rider_torque_csv() file
    for (const char* a : {"--rider", "torque-script"}) args.emplace_back(a);
    args.push_back(replay == "T_delta_Nm" ? kRef + "/fig3a-rig-log.csv" : replay);
    args.emplace_back("--torque-column");
    args.emplace_back(replay == "T_delta_Nm" ? "T_delta_Nm" : "T_Nm");
  }
  const Run r = run(args);
  REQUIRE(r.status == 0);
  const CsvTable t = read_csv(out);
  std::remove(out.c_str());
  return {rms_vs_log_deg(t, "phi_rad", log, "phi_deg"), rms_vs_log_deg(t, "delta_rad", log, "delta_deg")};
}

// The rider's own torque behind the log's T_delta. The March 2017 firmware computed T_delta = I_fw [A(v)
// x^-]_5 - T_S with I_fw = 0.1314, while the bars' physical upper assembly is I_u = 0.0413 (eq. 2: T_S = I_u
// delta''_bars - T_rider). With the bars following the model (delta''_bars = [A x^-]_5): T_rider = T_delta -
// (I_fw - I_u)[A x^-]_5. Replaying T_delta itself under icsc2017 would count the extra inertia twice.
std::string rider_torque_csv(const CsvTable& log, const std::string& profile) {
  const bikesim::config::Config cfg = bikesim::config::load_config(profile);
  const bikesim::core::StateSpace ss(cfg.parameters);
  const auto A = ss.A(cfg.run.speed_mps);
  const double extra_kgm2 =
      cfg.simulator.upper_assembly_inertia_kgm2 - cfg.virtual_rig.steering.upper_inertia_kgm2;
  const std::string path = "/tmp/" + unique_name("fig3a-rider") + ".csv";
  std::ofstream out(path);
  out << "t_s,T_Nm\n";
  // T_delta_Nm is the log's last column (its header line ends in CRLF, so the name carries a '\r').
  const std::size_t torque_column = log.header.size() - 1;
  REQUIRE(log.header.back().rfind("T_delta_Nm", 0) == 0);
  bikesim::core::Vector5 prior = bikesim::core::Vector5::Zero();
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    bikesim::core::Vector5 x;
    x << log.at(i, "yaw_deg"), log.at(i, "phi_deg"), log.at(i, "delta_deg"), log.at(i, "phidot_degps"),
        log.at(i, "deltadot_degps");
    x *= kRadPerDeg;
    if (i == 0) prior = x;
    out << log.at(i, "t_s") << "," << log.rows[i][torque_column] - extra_kgm2 * A.row(4).dot(prior) << "\n";
    prior = x;
  }
  return path;
}

}  // namespace

TEST_CASE(
    "Fig. 3a: against the real rig's log, default and icsc2017, hands-off and with the log's T_delta "
    "replayed") {
  // tests/reference/fig3a-rig-log.csv: the paper's rig-in-the-loop run, made by the March 2017 firmware,
  // which config/profiles/icsc2017.toml reproduces (rig-facts.md); a rider touched the bars (T_delta is not
  // zero).
  const CsvTable log = read_csv(kRef + "/fig3a-rig-log.csv");
  const std::vector<std::string> defaults = {"--rig", "virtual",  "--speed",
                                             "5",     "--x0-deg", "22.72302,13.15809,29.94748,42.86906"};
  const std::string profile = std::string(BIKESIM_SOURCE_DIR) + "/config/profiles/icsc2017.toml";
  const std::vector<std::string> icsc = {"--rig", "virtual", "--config", profile};
  const std::string rider = rider_torque_csv(log, profile);
  const std::vector<std::string> whipple = {"--rig", "none",     "--speed",
                                            "5",     "--x0-deg", "22.72302,13.15809,29.94748,42.86906"};
  const Fig3aRms base = fig3a_vs_log(log, whipple, "", "fig3a-whipple");  // baseline: the model alone
  const Fig3aRms d_off = fig3a_vs_log(log, defaults, "", "fig3a-default-off");
  const Fig3aRms d_rep = fig3a_vs_log(log, defaults, "T_delta_Nm", "fig3a-default-replay");
  const Fig3aRms i_off = fig3a_vs_log(log, icsc, "", "fig3a-icsc-off");
  const Fig3aRms i_raw = fig3a_vs_log(log, icsc, "T_delta_Nm", "fig3a-icsc-raw");
  const Fig3aRms i_rep = fig3a_vs_log(log, icsc, rider, "fig3a-icsc-replay");
  std::remove(rider.c_str());
  MESSAGE("RMS vs the rig log [deg] phi/delta: Whipple alone ", base.phi_deg, "/", base.delta_deg,
          "; default hands-off ", d_off.phi_deg, "/", d_off.delta_deg, ", replayed ", d_rep.phi_deg, "/",
          d_rep.delta_deg, "; icsc2017 hands-off ", i_off.phi_deg, "/", i_off.delta_deg,
          ", T_delta replayed ", i_raw.phi_deg, "/", i_raw.delta_deg, ", rider torque replayed ",
          i_rep.phi_deg, "/", i_rep.delta_deg);
  // Replaying the rider's torque comes closer than hands-off, under both settings (under icsc2017 the rider's
  // own torque; its raw T_delta counts the extra inertia twice and comes out worse).
  CHECK(i_rep.phi_deg + i_rep.delta_deg < i_raw.phi_deg + i_raw.delta_deg);
  CHECK(d_rep.phi_deg + d_rep.delta_deg < d_off.phi_deg + d_off.delta_deg);
  CHECK(i_rep.phi_deg + i_rep.delta_deg < i_off.phi_deg + i_off.delta_deg);
  // The firmware's settings bring the steer closer to its own log than bikesim's defaults (hands-off: 1.20 ->
  // 0.69).
  CHECK(i_off.delta_deg < d_off.delta_deg);
  CHECK(d_off.phi_deg < 3.0);  // similar damped oscillation, as the paper says of 3a vs 3b
}

TEST_CASE("bikesim simulate --rig virtual: hands-off at 3 m/s ends FALLEN") {
  const std::string fall = "/tmp/" + unique_name("fall") + ".csv";
  const Run r = run({"simulate", "--rig", "virtual", "--speed", "3", "--x0-deg", "2,0,0,0", "--duration",
                     "10", "--out", fall});
  REQUIRE(r.status == 0);
  CHECK(r.output.find("final state FALLEN") != std::string::npos);
  const CsvTable t = read_csv(fall);
  CHECK(t.rows.back()[t.column("state")] == 5.0);  // RunState::kFallen
  std::remove(fall.c_str());
}

TEST_CASE("bad arguments: a clear error naming the input, exit code 2") {
  const auto check = [](std::vector<std::string> args, const std::string& expected) {
    const Run r = run(std::move(args));
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find(expected) != std::string::npos);
  };
  check({"simulate", "--rig", "moon", "--out", "/tmp/x.csv"}, "--rig 'moon'");
  check({"simulate", "--rig", "none", "--x0-deg", "1,2", "--out", "/tmp/x.csv"}, "--x0-deg '1,2'");
  check({"simulate", "--rig", "none", "--speed", "-3", "--out", "/tmp/x.csv"}, "--speed -3");
  check({"simulate", "--rig", "none", "--duration", "0", "--out", "/tmp/x.csv"}, "--duration 0");
  check({"simulate", "--rig", "virtual", "--rider", "ghost", "--out", "/tmp/x.csv"}, "--rider 'ghost'");
  check(
      {"simulate", "--rig", "virtual", "--rider", "torque-script", "/nonexistent.csv", "--out", "/tmp/x.csv"},
      "/nonexistent.csv");
  check({"model", "--speeds", "5:1:1"}, "--speeds '5:1:1'");
  check({"simulate", "--rig", "none"}, "--out");
}

TEST_CASE(
    "a refused rider or torque script leaves no output file (the rig is built before --out is opened)") {
  const std::string out = "/tmp/" + unique_name("refused") + ".csv";
  for (const auto& rider :
       {std::vector<std::string>{"ghost"}, std::vector<std::string>{"torque-script", "/nonexistent.csv"}}) {
    std::vector<std::string> args = {"simulate", "--rig", "virtual", "--out", out, "--rider"};
    args.insert(args.end(), rider.begin(), rider.end());
    const Run r = run(args);
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK_FALSE(std::ifstream(out).good());
  }
  std::remove(out.c_str());
}

TEST_CASE("bikesim simulate --rig virtual: every cycle once, in order, across the writer thread's batches") {
  // 10 s = 10 001 rows: more than two batches of the CSV pipeline (4096 records) and a partial last one.
  const std::string out = "/tmp/" + unique_name("batches") + ".csv";
  const Run r =
      run({"simulate", "--rig", "virtual", "--speed", "5", "--duration", "10", "--out", out, "--quiet"});
  REQUIRE(r.status == 0);
  const CsvTable t = read_csv(out);
  REQUIRE(t.rows.size() == 10001);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.at(i, "cycle") != static_cast<double>(i)) {
      FAIL_CHECK("row " << i << " has cycle " << t.at(i, "cycle"));
      break;
    }
  }
  std::remove(out.c_str());
}
