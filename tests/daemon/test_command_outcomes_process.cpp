// Replies that tell the truth, against a real bikesimd on the virtual rig (docs/design.md §14): `resume`
// while RUNNING is "no change" (exit 8), `perturb` while PAUSED "rejected" (exit 4); a command sent to a
// stopped daemon gets "outcome unknown" (exit 7) and is NOT applied when the daemon continues (it used to
// be); a perturbation with --at-cycle shows in the recording from exactly that cycle, for exactly its cycles.
#include <doctest/doctest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "csv_table.hpp"
#include "daemon_fixture.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;

namespace {

using Ctl = ProgramRun;

// bikesimctl --ring --socket ARGS..., its exit status and output.
Ctl ctl(const DaemonFiles& files, const std::vector<std::string>& args) {
  std::vector<std::string> argv{bikesimctl_path(), "--ring", files.ring, "--socket", files.socket};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_program(argv, 20s, "ctl");
}

nlohmann::json status(const DaemonFiles& files) {
  const Ctl s = ctl(files, {"status", "--json"});
  return nlohmann::json::parse(s.output, nullptr, false);
}

bool wait_for_state(const DaemonFiles& files, const std::string& state) {
  for (int i = 0; i < 200; ++i) {
    const auto j = status(files);
    if (j.is_object() && j.value("state", "") == state) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

struct RunningDaemon {
  DaemonFiles files;
  ChildProcess daemon;
  explicit RunningDaemon(const std::string& extra = "")
      : files(extra), daemon({bikesimd_path(), "--config", files.config}, {}, files.log) {
    REQUIRE(wait_for_state(files, "RUNNING"));
  }
  ~RunningDaemon() {
    daemon.signal(SIGCONT);
    daemon.signal(SIGTERM);
    CHECK(daemon.wait_for(10s).value_or(-1) == 0);
  }
};

}  // namespace

TEST_CASE("applied, no change, rejected, and a command whose outcome was unknown is never applied later") {
  RunningDaemon d;
  const Ctl unchanged = ctl(d.files, {"resume"});
  CHECK_MESSAGE(unchanged.status == 8, unchanged.output);
  CHECK(contains(unchanged.output, "resume: no change"));
  const Ctl paused = ctl(d.files, {"pause"});
  CHECK_MESSAGE(paused.status == 0, paused.output);
  CHECK(contains(paused.output, "pause: applied by the loop at cycle"));
  const Ctl refused = ctl(d.files, {"perturb", "--roll", "--amplitude-nm", "5", "--duration-s", "0.1"});
  CHECK_MESSAGE(refused.status == 4, refused.output);
  CHECK(contains(refused.output, "perturb rejected (not applied): only while RUNNING"));

  d.daemon.signal(SIGSTOP);
  const Ctl unknown = ctl(d.files, {"resume", "--ack-timeout-s", "0.5"});
  d.daemon.signal(SIGCONT);
  CHECK_MESSAGE(unknown.status == 7, unknown.output);
  CHECK(contains(unknown.output, "resume: outcome unknown"));
  CHECK(contains(unknown.output, "check `bikesimctl status`"));
  // The loop takes commands in order: when this pause is decided, the late resume was taken (and dropped)
  // before.
  const Ctl after = ctl(d.files, {"pause"});
  CHECK_MESSAGE(after.status == 8, after.output);
  CHECK(status(d.files)["state"] == "PAUSED");
}

TEST_CASE("perturb --at-cycle: in the recording from exactly that cycle, for exactly its cycles") {
  RunningDaemon d;
  const std::string csv = d.files.dir + "/run.csv";
  const std::string record_log = d.files.dir + "/record.log";
  ChildProcess record({bikesimctl_path(), "--ring", d.files.ring, "--socket", d.files.socket, "record", csv,
                       "--duration", "4"},
                      {}, record_log);
  const std::uint64_t now = status(d.files)["cycle"].get<std::uint64_t>();
  const std::uint64_t at = now + 1500;
  const Ctl p = ctl(d.files, {"perturb", "--roll", "--amplitude-nm", "5", "--duration-s", "0.05",
                              "--at-cycle", std::to_string(at), "--ack-timeout-s", "10"});
  CHECK_MESSAGE(p.status == 0, p.output);
  CHECK(contains(p.output, "applied by the loop at cycle " + std::to_string(at) + " "));
  const Ctl passed = ctl(d.files, {"perturb", "--roll", "--amplitude-nm", "5", "--duration-s", "0.05",
                                   "--at-cycle", std::to_string(now)});
  CHECK_MESSAGE(passed.status == 4, passed.output);
  CHECK(contains(passed.output, "had already passed"));
  REQUIRE(record.wait_for(20s).value_or(-1) == 0);

  const CsvTable table = read_csv(csv);
  const std::size_t cycle = table.column("cycle"), t_phi = table.column("T_phi_Nm");
  std::size_t pushed = 0, checked = 0;
  for (const auto& row : table.rows) {
    const auto k = static_cast<std::uint64_t>(row[cycle]);
    const double torque = row[t_phi];
    if (k >= at - 1 && k <= at + 50) {
      ++checked;
      CHECK_MESSAGE((torque == 5.0) == (k >= at && k < at + 50), "cycle " << k << " T_phi " << torque);
    }
    pushed += torque != 0.0;
  }
  CHECK(checked == 52);  // the recording holds every cycle around the pulse
  CHECK(pushed == 50);   // and no other torque (the rejected one never acted)
}

namespace {

// `resume` until the loop applies it; while the bars still move to x0 (after reset / clear-fault) it is
// rejected with that reason, and that is the only other reply allowed.
Ctl resume_when_homed(const DaemonFiles& files) {
  Ctl r;
  for (int i = 0; i < 200; ++i) {
    r = ctl(files, {"resume"});
    if (r.status != 4 || !contains(r.output, "still moving to x0")) return r;
    std::this_thread::sleep_for(50ms);
  }
  return r;
}

}  // namespace

TEST_CASE(
    "a real bikesimd: FAULT (end-stop) from a roll pulse at 3 m/s, clear-fault, reset, resume -> RUNNING") {
  DaemonFiles files("[run]\nautostart = false\n");
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_state(files, "READY"));
  const Ctl start = resume_when_homed(files);
  REQUIRE_MESSAGE(start.status == 0, start.output);
  REQUIRE(ctl(files, {"set-speed", "3"}).status == 0);  // below the weave speed
  const Ctl pulse = ctl(files, {"perturb", "--roll", "--amplitude-nm", "10", "--duration-s", "0.1"});
  REQUIRE_MESSAGE(pulse.status == 0, pulse.output);
  REQUIRE(wait_for_state(files, "FAULT"));
  CHECK(status(files)["fault"] == "steer beyond end-stop");

  // What FAULT allows (docs/design.md §15): resume and reset are rejected, set-speed is applied.
  const Ctl early = ctl(files, {"resume"});
  CHECK_MESSAGE(early.status == 4, early.output);
  CHECK(contains(early.output, "clear-fault first"));
  CHECK(ctl(files, {"reset", "--x0-deg", "0,0,0,0"}).status == 4);
  CHECK(ctl(files, {"set-speed", "5"}).status == 0);  // self-stable: the recovered run stays up

  const Ctl clear = ctl(files, {"clear-fault"});
  CHECK_MESSAGE(clear.status == 0, clear.output);
  CHECK(contains(clear.output, "clear_fault: applied by the loop at cycle"));
  CHECK(status(files)["state"] == "READY");
  const Ctl reset = ctl(files, {"reset", "--x0-deg", "0,0,0,0"});
  CHECK_MESSAGE(reset.status == 0, reset.output);
  const Ctl resume = resume_when_homed(files);
  CHECK_MESSAGE(resume.status == 0, resume.output);
  CHECK(contains(resume.output, "resume: applied by the loop at cycle"));
  const auto running = status(files);
  CHECK(running["state"] == "RUNNING");
  CHECK(running["fault"] == "none");
  // A no-op is told apart from a change.
  const Ctl again = ctl(files, {"clear-fault"});
  CHECK_MESSAGE(again.status == 8, again.output);
  CHECK(ctl(files, {"resume"}).status == 8);
  daemon.signal(SIGTERM);
  CHECK(daemon.wait_for(10s).value_or(-1) == 0);
  CHECK(contains(read_file(files.log), "motor stopped, drive disabled"));
}

TEST_CASE("a real bikesimd: FALLEN at 3 m/s, reset, resume -> RUNNING") {
  DaemonFiles files("[run]\nautostart = false\nspeed_mps = 3.0\ninitial_state_deg = [2.0, 0.0, 0.0, 0.0]\n");
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_state(files, "READY"));
  REQUIRE(resume_when_homed(files).status == 0);
  REQUIRE(wait_for_state(files, "FALLEN"));
  const Ctl early = ctl(files, {"resume"});
  CHECK_MESSAGE(early.status == 4, early.output);
  CHECK(contains(early.output, "reset first"));
  CHECK(ctl(files, {"clear-fault"}).status == 8);  // nothing latched: no change
  CHECK(ctl(files, {"set-speed", "5"}).status == 0);
  const Ctl reset = ctl(files, {"reset", "--x0-deg", "0,0,0,0"});
  CHECK_MESSAGE(reset.status == 0, reset.output);
  const Ctl resume = resume_when_homed(files);
  CHECK_MESSAGE(resume.status == 0, resume.output);
  CHECK(status(files)["state"] == "RUNNING");
  daemon.signal(SIGTERM);
  CHECK(daemon.wait_for(10s).value_or(-1) == 0);
}
