// `bikesimctl trial run` against a real bikesimd on the virtual rig: every cycle of the trial in cycles.csv,
// each perturbation there from exactly the cycle the loop applied it at, for exactly its cycles, every
// command applied at its requested cycle; an existing run folder is refused; Ctrl-C cancels what is still
// scheduled (nothing acts after the trial) and marks the run aborted.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bikesim/ipc/control_client.hpp"
#include "csv_table.hpp"
#include "daemon_fixture.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// Two phases, random roll pulses (seeded, random sign) and a fixed one.
std::string protocol_text(double phase_s) {
  return "[protocol]\nname = \"test-trial\"\nseed = 11\n"
         "[[phase]]\nname = \"a\"\nduration_s = " +
         std::to_string(phase_s) +
         "\nspeed_mps = 4.8\n"
         "[[phase.pulse]]\naxis = \"roll\"\namplitude_Nm = 4\nduration_s = 0.05\ncount = 3\nwindow_s = "
         "[0.3, " +
         std::to_string(phase_s - 0.2) +
         "]\nmin_gap_s = 0.3\nrandom_sign = true\n"
         "[[phase]]\nname = \"b\"\nduration_s = " +
         std::to_string(phase_s) +
         "\nspeed_mps = 4.6\n"
         "[[phase.pulse]]\naxis = \"roll\"\namplitude_Nm = 3\nduration_s = 0.03\ntimes_s = [0.5]\n";
}

// An idle timeout of 1 s: the trial's connection must stay open through the seconds without commands (its
// keep-alive) and while its scheduled commands wait.
struct Daemon {
  DaemonFiles files{"", "control_idle_timeout_s = 1.0\n"};
  ChildProcess process;
  Daemon() : process({bikesimd_path(), "--config", files.config}, {}, files.log) {
    REQUIRE(wait_for_text(files.log, "ready: loop running", 30s));
    std::this_thread::sleep_for(300ms);  // RUNNING (autostart) after the first cycles
  }
  ~Daemon() {
    process.signal(SIGTERM);
    CHECK(process.wait_for(10s).value_or(-1) == 0);
  }
  // `bikesimctl trial run` of protocol_text(phase_s) (written into the daemon's folder) for SUBJECT into OUT.
  [[nodiscard]] std::vector<std::string> trial_run(double phase_s, const std::string& subject,
                                                   const std::string& out) const {
    const std::string protocol = files.dir + "/trial-" + subject + ".toml";
    std::ofstream(protocol) << protocol_text(phase_s);
    return ctl({"trial", "run", protocol, "--subject", subject, "--out", out});
  }
  [[nodiscard]] std::vector<std::string> ctl(const std::vector<std::string>& args) const {
    std::vector<std::string> argv{bikesimctl_path(), "--ring",   files.ring,  "--socket",
                                  files.socket,      "--config", files.config};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
};

json read_json(const std::string& path) { return json::parse(read_file(path)); }

}  // namespace

TEST_CASE("trial run: every cycle recorded, each command applied at its requested cycle, pulses exact") {
  Daemon d;
  const std::string out = d.files.dir + "/run1", log = d.files.dir + "/trial.log";
  ChildProcess trial(d.trial_run(2.0, "S01", out), {}, log);
  const auto rc = trial.wait_for(60s);
  REQUIRE(rc.has_value());
  CHECK_MESSAGE(*rc == 0, read_file(log));

  const json run = read_json(out + "/run.json");
  CHECK(run["completed"] == true);
  CHECK(run["kind"] == "daemon");
  CHECK(run["subject"] == "S01");
  const auto first = run["start_cycle"].get<std::uint64_t>();
  const CsvTable cycles = read_csv(out + "/cycles.csv");
  REQUIRE(cycles.rows.size() == 4000);  // 2 phases x 2 s at 1 kHz, no gap
  const std::size_t cycle = cycles.column("cycle"), t_phi = cycles.column("T_phi_Nm");
  for (std::size_t i = 0; i < cycles.rows.size(); ++i)
    REQUIRE(static_cast<std::uint64_t>(cycles.rows[i][cycle]) == first + i);

  std::size_t perturbations = 0, pulse_cycles = 0;
  for (const json& c : run["commands"]) {
    CHECK(c["outcome"] == "applied");
    CHECK(c["applied_cycle"] == c["requested_cycle"]);
    if (c["cmd"] != "perturb") continue;
    ++perturbations;
    const auto at = c["applied_cycle"].get<std::uint64_t>() - first;
    const auto n = c["duration_cycles"].get<std::uint64_t>();
    const double amplitude = c["amplitude_Nm"].get<double>();
    CHECK(cycles.rows[at - 1][t_phi] == 0.0);
    for (std::uint64_t k = 0; k < n; ++k) CHECK(cycles.rows[at + k][t_phi] == amplitude);
    CHECK(cycles.rows[at + n][t_phi] == 0.0);
    pulse_cycles += n;
  }
  CHECK(perturbations == 4);
  std::size_t pushed = 0;
  for (const auto& row : cycles.rows) pushed += row[t_phi] != 0.0;
  CHECK(pushed == pulse_cycles);  // no other torque in the whole trial

  // The server polls every 2 ms while replies wait, never busier: a spin (an idle deadline in the past) would
  // count millions of wake-ups over the trial.
  auto control = bikesim::ipc::ControlClient::connect(d.files.socket);
  REQUIRE(control.ok());
  auto status = control->request(json{{"cmd", "status"}}, 5s);
  REQUIRE(status.ok());
  CHECK(status.value()["control"]["poll_wakeups"].get<std::uint64_t>() < 20000);
  CHECK(status.value()["control"]["idle_closed"] == 0);

  ChildProcess again(d.trial_run(2.0, "S01", out), {}, log + "2");
  CHECK(again.wait_for(20s).value_or(-1) == 2);
  CHECK(contains(read_file(log + "2"), "exists"));
}

TEST_CASE("trial run: Ctrl-C cancels what is scheduled, marks the run aborted, and nothing acts afterwards") {
  Daemon d;
  const std::string out = d.files.dir + "/aborted", log = d.files.dir + "/trial.log";
  ChildProcess trial(d.trial_run(6.0, "S02", out), {}, log);
  REQUIRE(wait_for_text(log, "Ctrl-C", 10s));
  std::this_thread::sleep_for(1500ms);
  trial.signal(SIGINT);
  const auto rc = trial.wait_for(20s);
  REQUIRE(rc.has_value());
  CHECK_MESSAGE(*rc == 9, read_file(log));
  const json run = read_json(out + "/run.json");
  CHECK(run["completed"] == false);
  CHECK(contains(run["end_reason"].get<std::string>(), "aborted"));
  std::size_t cancelled = 0, applied = 0;
  for (const json& c : run["commands"]) {
    const std::string o = c["outcome"];
    CHECK((o == "applied" || o == "rejected" || o == "not sent"));
    if (o == "rejected") {
      CHECK(contains(c["reason"].get<std::string>(), "cancelled"));
      ++cancelled;
    }
    applied += o == "applied";
  }
  CHECK(applied >= 1);    // the phase start at least
  CHECK(cancelled >= 1);  // sent ahead (2 s), taken back

  // The next 3 s of the daemon: no pulse acts (a scheduled one would show as T_phi).
  const std::string csv = d.files.dir + "/after.csv";
  ChildProcess record(d.ctl({"record", csv, "--duration", "3"}), {}, d.files.dir + "/record.log");
  REQUIRE(record.wait_for(20s).value_or(-1) == 0);
  const CsvTable after = read_csv(csv);
  const std::size_t t_phi = after.column("T_phi_Nm");
  std::size_t pushed = 0;
  for (const auto& row : after.rows) pushed += row[t_phi] != 0.0;
  CHECK(pushed == 0);
}
