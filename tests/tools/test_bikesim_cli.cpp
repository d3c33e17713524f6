// The offline tool `bikesim` as a user runs it: model output (text and JSON), simulate --rig none|virtual to CSV, the
// comparison with the real rig's log of the paper's Fig. 3a, and clear errors with exit code 2 for bad arguments.
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "csv_table.hpp"
#include "reference_data.hpp"
#include "bikesim/core/units.hpp"

using bikesim::core::kRadPerDeg;

using namespace bikesim::test;
using namespace std::chrono_literals;

namespace {

const std::string kBikesim = std::string(BIKESIM_BINARY_DIR) + "/tools/bikesim/bikesim";
const std::string kRef = BIKESIM_REFERENCE_DIR;

struct Run {
  int status;
  std::string output;
};

Run run(std::vector<std::string> args) {
  const std::string log = "/tmp/" + unique_name("bikesim-cli") + ".log";
  args.insert(args.begin(), kBikesim);
  ChildProcess p(args, {}, log);
  const auto status = p.wait_for(120s);
  Run r{status.value_or(-1), read_file(log)};
  std::remove(log.c_str());
  return r;
}

// RMS difference of a column of our CSV (rad) against a column of the rig log (deg), over the log's 3 s.
double rms_vs_log_deg(const CsvTable& ours, const std::string& column, const CsvTable& log, const std::string& log_col) {
  const std::size_t n = std::min(ours.rows.size(), log.rows.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += std::pow(ours.at(i, column) / kRadPerDeg - log.at(i, log_col), 2);
  return std::sqrt(sum / static_cast<double>(n));
}

}  // namespace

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

TEST_CASE("bikesim simulate --rig none: the Whipple model alone from the Fig. 3 x0 (3 s, 3001 rows, decaying)") {
  const std::string out = "/tmp/" + unique_name("fig3b") + ".csv";
  const Run r = run({"simulate", "--rig", "none", "--speed", "5", "--x0-deg", "22.72,13.15,29.94,42.86", "--duration",
                     "3", "--out", out});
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
  // Pitch is filled: near the upright value lambda = pi/10 (benchmark.json -> pitch), varying with roll and steer.
  CHECK(std::abs(t.at(0, "pitch_rad") - 0.3141592653589793) < 2.0 * kRadPerDeg);
  CHECK(t.at(0, "pitch_rad") != 0.3141592653589793);
  CHECK(std::abs(t.at(3000, "pitch_rad") - 0.3141592653589793) < std::abs(t.at(0, "pitch_rad") - 0.3141592653589793));
  std::remove(out.c_str());
}

TEST_CASE("Fig. 3a: against the real rig's log, replaying its T_delta comes closer than hands-off") {
  // tests/reference/fig3a-rig-log.csv: the paper's rig-in-the-loop run (oliverlee/phobos); a rider touched the bars.
  const CsvTable log = read_csv(kRef + "/fig3a-rig-log.csv");
  const std::string hands_off = "/tmp/" + unique_name("fig3a-handsoff") + ".csv";
  const std::string replay = "/tmp/" + unique_name("fig3a-replay") + ".csv";
  const std::string cfg = kRef + "/fig3a.toml";
  REQUIRE(run({"simulate", "--rig", "virtual", "--config", cfg, "--duration", "3", "--out", hands_off}).status == 0);
  REQUIRE(run({"simulate", "--rig", "virtual", "--config", cfg, "--duration", "3", "--rider", "torque-script",
               kRef + "/fig3a-rig-log.csv", "--torque-column", "T_delta_Nm", "--out", replay})
              .status == 0);
  const CsvTable a = read_csv(hands_off), b = read_csv(replay);
  const double a_phi = rms_vs_log_deg(a, "phi_rad", log, "phi_deg"), a_delta = rms_vs_log_deg(a, "delta_rad", log, "delta_deg");
  const double b_phi = rms_vs_log_deg(b, "phi_rad", log, "phi_deg"), b_delta = rms_vs_log_deg(b, "delta_rad", log, "delta_deg");
  MESSAGE("vs the rig log: hands-off RMS phi ", a_phi, " deg, delta ", a_delta, " deg; replayed T_delta RMS phi ", b_phi,
          " deg, delta ", b_delta, " deg");
  CHECK(b_phi + b_delta < a_phi + a_delta);
  CHECK(a_phi < 3.0);  // similar damped oscillation, as the paper says of 3a vs 3b
  std::remove(hands_off.c_str());
  std::remove(replay.c_str());
}

TEST_CASE("bikesim simulate --rig virtual: hands-off at 3 m/s ends FALLEN") {
  const std::string fall = "/tmp/" + unique_name("fall") + ".csv";
  const Run r = run({"simulate", "--rig", "virtual", "--speed", "3", "--x0-deg", "2,0,0,0", "--duration", "10",
                     "--out", fall});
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
  check({"simulate", "--rig", "virtual", "--rider", "torque-script", "/nonexistent.csv", "--out", "/tmp/x.csv"},
        "/nonexistent.csv");
  check({"model", "--speeds", "5:1:1"}, "--speeds '5:1:1'");
  check({"simulate", "--rig", "none"}, "--out");
}
