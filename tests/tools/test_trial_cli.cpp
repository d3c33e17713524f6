// Trials offline as a researcher runs them: `bikesim simulate --protocol` writes a run folder; the same seed
// gives the same files; each pulse shows in cycles.csv at exactly its applied cycle for exactly its number of
// cycles; existing outputs and bad protocols are refused (exit 2) before anything is written.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "child_process.hpp"
#include "csv_table.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

const std::string kBikesim = std::string(BIKESIM_BINARY_DIR) + "/tools/bikesim/bikesim";

using Run = ProgramRun;

Run run(std::vector<std::string> args) {
  args.insert(args.begin(), kBikesim);
  return run_program(args, 300s, "bikesim-trial");
}

std::string write_protocol(const std::string& text) {
  const std::string path = "/tmp/" + unique_name("protocol") + ".toml";
  std::ofstream(path) << text;
  return path;
}

// 8 s at 3 and 3.5 m/s with a balance rider: 4 random roll pulses with random sign, a fixed half-sine roll
// pulse and a fixed steer pulse.
const char* kRandomTrial = R"([protocol]
name = "test-random"
seed = 11
[[phase]]
name = "warm-up"
duration_s = 1
speed_mps = 3
[[phase]]
name = "pulses"
duration_s = 7
speed_mps = 3.5
[[phase.pulse]]
axis = "roll"
amplitude_Nm = 15
duration_s = 0.05
count = 4
window_s = [0.5, 4.5]
min_gap_s = 0.8
random_sign = true
[[phase.pulse]]
axis = "roll"
shape = "half-sine"
amplitude_Nm = -12
duration_s = 0.2
times_s = [5.5]
[[phase.pulse]]
axis = "steer"
amplitude_Nm = 1.5
duration_s = 0.2
times_s = [6.5]
[[marker]]
name = "go"
time_s = 1.5
)";

// `bikesim simulate --protocol PROTOCOL --rider balance --out OUT --quiet` plus `extra`.
Run simulate_trial(const std::string& protocol, const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"simulate", "--protocol", protocol, "--rider",
                                "balance",  "--out",      out,      "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run(args);
}

nlohmann::json run_json(const std::string& dir) {
  return nlohmann::json::parse(read_file(dir + "/run.json"));
}

nlohmann::json without_wall_clock(nlohmann::json j) {
  for (const char* k : {"start_utc", "end_utc", "wall_time_s"}) j.erase(k);
  return j;
}

}  // namespace

TEST_CASE("a random-perturbation protocol run offline twice with one seed gives identical files") {
  const std::string protocol = write_protocol(kRandomTrial);
  const std::string a = "/tmp/" + unique_name("trial-a"), b = "/tmp/" + unique_name("trial-b"),
                    c = "/tmp/" + unique_name("trial-c");
  REQUIRE(simulate_trial(protocol, a).status == 0);
  REQUIRE(simulate_trial(protocol, b).status == 0);
  REQUIRE(simulate_trial(protocol, c, {"--protocol-seed", "12"}).status == 0);
  CHECK(read_file(a + "/cycles.csv") == read_file(b + "/cycles.csv"));
  CHECK(read_file(a + "/events.csv") == read_file(b + "/events.csv"));
  CHECK(without_wall_clock(run_json(a)) == without_wall_clock(run_json(b)));
  CHECK(read_file(a + "/events.csv") != read_file(c + "/events.csv"));  // another seed, other pulse times
  CHECK(run_json(c)["protocol"]["seed"] == 12);

  const nlohmann::json j = run_json(a);
  CHECK(j["completed"] == true);
  CHECK(j["kind"] == "offline");
  CHECK(j["protocol"]["name"] == "test-random");
  CHECK(j["protocol"]["text"] == kRandomTrial);
  CHECK(j["start_cycle"] == 1);
  CHECK(j["recording"]["rows"] == 8000);
  CHECK(j["build"]["commit"].get<std::string>().size() >= 7);
  CHECK(j["codes"]["state"]["5"] == "FALLEN");
  CHECK(j["parameters"]["w"] == 1.02);
  CHECK(j["config"]["effective"]["safety.perturb_roll_max_Nm"] == "100");
  REQUIRE(j["markers"].size() == 3);
  CHECK(j["markers"][2]["name"] == "go");
  CHECK(j["markers"][2]["cycle"] == 1501);
  // t_s is exact: cycle 1 at 1 kHz is 0.001.
  const std::string csv = read_file(a + "/cycles.csv");
  CHECK(csv.find("\n0.001,1,") != std::string::npos);
  CHECK(csv.find("\n1.001,1001,") != std::string::npos);
  for (const auto& d : {a, b, c}) fs::remove_all(d);
  fs::remove(protocol);
}

TEST_CASE(
    "offline: each perturbation is in cycles.csv at exactly its applied cycle, for exactly its cycles") {
  const std::string protocol = write_protocol(kRandomTrial);
  const std::string dir = "/tmp/" + unique_name("trial-pulses");
  REQUIRE(simulate_trial(protocol, dir).status == 0);
  const CsvTable t = read_csv(dir + "/cycles.csv");
  const nlohmann::json j = run_json(dir);
  const auto first = static_cast<std::uint64_t>(t.rows.front()[t.column("cycle")]);
  int pulses = 0;
  for (const auto& c : j["commands"]) {
    if (c["cmd"] != "perturb") continue;
    REQUIRE(c["outcome"] == "applied");
    const auto at = c["applied_cycle"].get<std::uint64_t>(), n = c["duration_cycles"].get<std::uint64_t>();
    CHECK(at == c["requested_cycle"].get<std::uint64_t>());
    const double amp = c["amplitude_Nm"];
    const bool roll = c["kind"] == "roll";
    const std::size_t col = t.column(roll ? "T_phi_Nm" : "T_delta_Nm");
    INFO("pulse at cycle " << at);
    if (roll) {
      // T_phi is the pulse itself: 0 before and after, amplitude x shape factor in each of its n cycles.
      CHECK(t.rows[at - 1 - first][col] == 0.0);
      for (std::uint64_t k = at; k < at + n; ++k) {
        const double f =
            c["shape"] == "half-sine" ? std::sin(std::numbers::pi * (double(k - at) + 0.5) / double(n)) : 1.0;
        CHECK(t.rows[k - first][col] == amp * f);
      }
      CHECK(t.rows[at + n - first][col] == 0.0);
    } else {
      // A steer pulse adds to T_delta: a step of the amplitude at its first cycle and back after its last.
      const auto step = [&](std::uint64_t k) { return t.rows[k - first][col] - t.rows[k - 1 - first][col]; };
      CHECK(step(at) == doctest::Approx(amp).epsilon(0.1));
      CHECK(step(at + n) == doctest::Approx(-amp).epsilon(0.1));
      for (std::uint64_t k = at + 1; k < at + n; ++k) CHECK(std::abs(step(k)) < 0.2 * std::abs(amp));
    }
    ++pulses;
  }
  CHECK(pulses == 6);
  const std::string events = read_file(dir + "/events.csv");
  CHECK(events.rfind("cycle,t_s,kind,name,detail\n", 0) == 0);
  CHECK(events.find(",marker,go,") != std::string::npos);
  CHECK(events.find(",marker,phase pulses,") != std::string::npos);
  CHECK(
      events.find(",perturbation,steer,axis=steer;amplitude_Nm=1.5;duration_cycles=200;shape=rectangular") !=
      std::string::npos);
  fs::remove_all(dir);
  fs::remove(protocol);
}

TEST_CASE(
    "existing outputs are never overwritten without --force, bad protocols exit 2 before anything runs") {
  const std::string protocol = write_protocol(kRandomTrial);
  const std::string dir = "/tmp/" + unique_name("trial-exists");
  fs::create_directories(dir);
  std::ofstream(dir + "/keep.txt") << "yesterday";
  Run r = run({"simulate", "--protocol", protocol, "--out", dir});
  CHECK(r.status == 2);
  CHECK(r.output.find(dir + " exists") != std::string::npos);
  CHECK(read_file(dir + "/keep.txt") == "yesterday");
  CHECK(!fs::exists(dir + "/cycles.csv"));
  CHECK(simulate_trial(protocol, dir, {"--force"}).status == 0);
  CHECK(fs::exists(dir + "/cycles.csv"));

  const std::string csv = "/tmp/" + unique_name("keep") + ".csv";
  std::ofstream(csv) << "t_s\n1\n";
  r = run({"simulate", "--rig", "none", "--duration", "0.01", "--out", csv});
  CHECK(r.status == 2);
  CHECK(r.output.find(csv + " exists") != std::string::npos);
  CHECK(read_file(csv) == "t_s\n1\n");
  CHECK(run({"simulate", "--rig", "none", "--duration", "0.01", "--out", csv, "--force"}).status == 0);
  CHECK(read_file(csv).size() > 100);

  const auto refused = [](const std::string& text, std::initializer_list<const char*> expected) {
    const std::string p = write_protocol(text);
    const std::string out = "/tmp/" + unique_name("trial-bad");
    const Run bad = run({"simulate", "--protocol", p, "--out", out});
    INFO(bad.output);
    CHECK(bad.status == 2);
    CHECK(bad.output.find(p) != std::string::npos);
    for (const char* e : expected) CHECK(bad.output.find(e) != std::string::npos);
    CHECK(!fs::exists(out));  // refused before anything started
    fs::remove(p);
  };
  refused("[[phase]]\nduration_s = 1\nspeed = 3\n", {"unknown key 'phase[0].speed'"});
  refused("[[phase]]\nduration_s = -1\n", {"phase[0].duration_s"});
  refused("[[phase]]\nduration_s = 2\n[[phase]]\nstart_s = 1\nduration_s = 1\n",
          {"phase[1].start_s", "overlaps"});
  refused("[[phase]]\nduration_s = 1\n[[phase.pulse]]\namplitude_Nm = 101\ntimes_s = [0]\n",
          {"phase[0].pulse[0].amplitude_Nm = 101", "safety.perturb_roll_max_Nm"});
  refused("[[phase]]\nduration_s = 1\nspeed_mps = 11\n", {"phase[0].speed_mps = 11", "[0, 10]"});
  const Run missing = run({"simulate", "--protocol", "/nonexistent/p.toml", "--out", "/tmp/x"});
  CHECK(missing.status == 2);
  CHECK(missing.output.find("/nonexistent/p.toml") != std::string::npos);
  fs::remove_all(dir);
  fs::remove(csv);
  fs::remove(protocol);
}

TEST_CASE("bikesim sweep: one run folder per grid point and a summary row each, every point checked first") {
  const std::string protocol = write_protocol(
      "[[phase]]\nduration_s = 1\nspeed_mps = 3\n[[phase.pulse]]\namplitude_Nm = 10\ncount = 1\nrandom_sign "
      "= true\n");
  const std::string dir = "/tmp/" + unique_name("sweep");
  const Run r = run({"sweep", "--protocol", protocol, "--speeds", "3,4.5", "--seeds", "1,2", "--riders",
                     "balance,hands-off", "--jobs", "2", "--out", dir, "--quiet"});
  INFO(r.output);
  REQUIRE(r.status == 0);
  const std::string summary = read_file(dir + "/summary.csv");
  std::size_t lines = 0;
  for (char ch : summary) lines += ch == '\n';
  CHECK(lines == 1 + 8);  // 2 speeds x 2 seeds x 2 riders
  CHECK(summary.rfind("point,dir,speed_mps,config,seed,rider,rider_delay_s,final_state,", 0) == 0);
  CHECK(summary.find("\n8,point-0008,4.5,,2,hands-off,,RUNNING,,1000,") != std::string::npos);
  for (int i = 1; i <= 8; ++i) {
    const std::string point = dir + "/point-000" + std::to_string(i);
    CHECK(fs::exists(point + "/cycles.csv"));
    CHECK(run_json(point)["completed"] == true);
  }
  // The seed is the point's protocol seed; the speed replaces the phase's.
  CHECK(run_json(dir + "/point-0002")["protocol"]["seed"] == 1);
  CHECK(run_json(dir + "/point-0003")["protocol"]["seed"] == 2);
  CHECK(read_file(dir + "/point-0005/cycles.csv").find("\n0.001,1,4.5,") != std::string::npos);
  // Same folder again: refused; a bad speed: refused before any folder exists.
  CHECK(run({"sweep", "--protocol", protocol, "--out", dir, "--quiet"}).status == 2);
  const std::string dir2 = "/tmp/" + unique_name("sweep-bad");
  const Run bad = run({"sweep", "--protocol", protocol, "--speeds", "3,12", "--out", dir2});
  CHECK(bad.status == 2);
  CHECK(bad.output.find("speed_mps = 12") != std::string::npos);
  CHECK(!fs::exists(dir2));
  // A rider delay outside the file key's range: refused with that range, before any folder exists.
  const Run late = run({"sweep", "--protocol", protocol, "--riders", "balance", "--rider-delays-s",
                        "0.05,1.01", "--out", dir2});
  CHECK(late.status == 2);
  CHECK(late.output.find("--rider-delays-s 1.01: allowed [0, 1] s (rig.virtual.rider.balance_delay_s)") !=
        std::string::npos);
  CHECK(!fs::exists(dir2));
  fs::remove_all(dir);
  fs::remove(protocol);
}
