// Every tool against bad inputs, as real processes on real files (issue 10, items 9-12): bounded reads
// (devices, FIFOs, directories, oversized files), the same input checks on every path, write errors on stdout
// reported, and the exit codes and messages of the README (2 bad command line, 78 bad configuration, the
// input always named). A hang would show as a process still running after the wait below (a hang detector,
// not a timing assertion).
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "../daemon/daemon_fixture.hpp"
#include "child_process.hpp"
#include "csv_table.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;

namespace {

const std::string kBin = BIKESIM_BINARY_DIR;
const std::string kBikesim = kBin + "/tools/bikesim/bikesim";
const std::string kBikesimd = kBin + "/daemon/bikesimd";
const std::string kCtl = kBin + "/tools/bikesimctl/bikesimctl";
const std::string kRig = kBin + "/tools/bikesim-rig/bikesim-rig";
const std::string kMaster = kBin + "/tools/bikesim-rig/bikesim-can-master";

using Run = ProgramRun;

Run run(const std::vector<std::string>& argv) { return run_program(argv, 30s, "tool-inputs"); }

// Runs `argv` with stdout sent to `stdout_path` (e.g. /dev/full); the output is stderr only.
Run run_with_stdout(std::vector<std::string> argv, const std::string& stdout_path) {
  std::vector<std::string> sh = {"/bin/sh", "-c", "exec \"$@\" > " + stdout_path, "sh"};
  sh.insert(sh.end(), argv.begin(), argv.end());
  return run(sh);
}

bool has(const Run& r, const std::string& what) { return r.output.find(what) != std::string::npos; }

// A scratch folder with a FIFO, a directory and files, removed at the end.
struct Scratch {
  std::string dir = "/tmp/" + unique_name("tool-inputs");
  Scratch() { std::filesystem::create_directories(dir + "/a-directory"); }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string fifo() const {
    const std::string p = dir + "/a-fifo";
    if (!std::filesystem::exists(p)) REQUIRE(::mkfifo(p.c_str(), 0600) == 0);
    return p;
  }
  std::string file(const std::string& name, const std::string& text) const {
    const std::string p = dir + "/" + name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string directory() const { return dir + "/a-directory"; }
};

const std::vector<std::string> kSimVirtual = {kBikesim, "simulate", "--rig",     "virtual", "--duration",
                                              "0.05",   "--out",    "/dev/null", "--quiet"};
std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

}  // namespace

TEST_CASE(
    "a config that is a device, a FIFO, a directory, missing or too large: exit 78 at once, the file named") {
  Scratch s;
  const std::string big = s.dir + "/big.toml";
  { std::ofstream(big) << "# nothing\n"; }
  std::filesystem::resize_file(big, (1u << 20) + 1);  // sparse: one byte above the limit
  struct Case {
    std::string path, why;
  };
  const std::vector<Case> cases = {{"/dev/zero", "is a character device"},
                                   {s.fifo(), "is a FIFO"},
                                   {s.directory(), "is a directory"},
                                   {s.dir + "/missing.toml", "does not exist"},
                                   {big, "is too large"}};
  for (const auto& c : cases) {
    CAPTURE(c.path);
    for (const auto& argv : {std::vector<std::string>{kBikesimd, "--config", c.path, "--check-config"},
                             std::vector<std::string>{kBikesim, "model", "--config", c.path},
                             with(kSimVirtual, {"--config", c.path}),
                             std::vector<std::string>{kRig, "--can", "vcan-none", "--config", c.path},
                             std::vector<std::string>{kMaster, "--can", "vcan-none", "--config", c.path}}) {
      CAPTURE(argv[0]);
      const Run r = run(argv);
      CHECK(r.status == 78);
      CHECK(has(r, c.path + ": config file " + c.why));
      CHECK(has(r, "allowed: a regular file of at most 1048576 bytes"));
    }
  }
}

TEST_CASE("a torque script that is a device, a FIFO or a directory is refused at once and named as such") {
  Scratch s;
  for (const auto& [path, why] :
       std::vector<std::pair<std::string, std::string>>{{"/dev/zero", "is a character device"},
                                                        {s.fifo(), "is a FIFO"},
                                                        {s.directory(), "is a directory"}}) {
    CAPTURE(path);
    const Run r = run(with(kSimVirtual, {"--rider", "torque-script", path}));
    CHECK(r.status == 2);
    CHECK(has(r, path + ": torque script " + why));
    const Run rig = run({kRig, "--can", "vcan-none", "--rider", "torque-script", path});
    CHECK(rig.status == 2);
    CHECK(has(rig, path + ": torque script " + why));
  }
}

TEST_CASE("a torque script with a UTF-8 byte order mark is read, a 10 MB field is not echoed whole") {
  Scratch s;
  const std::string bom = s.file("bom.csv", "\xEF\xBB\xBFt_s,T_Nm\n0,0.5\n1,0.5\n");
  const Run ok = run(with(kSimVirtual, {"--rider", "torque-script", bom}));
  CHECK_MESSAGE(ok.status == 0, ok.output);
  const std::string huge = s.file("huge.csv", "t_s,T_Nm\n0," + std::string(10u << 20, '7') + "x\n");
  const Run bad = run(with(kSimVirtual, {"--rider", "torque-script", huge}));
  CHECK(bad.status == 2);
  CHECK(has(bad, huge + ":2:2: column 'T_Nm'"));
  CHECK(has(bad, "(10485761 bytes)"));
  CHECK(bad.output.size() < 2000);
}

TEST_CASE("a huge string value in the config is not echoed whole, a NUL inside a string is refused") {
  Scratch s;
  const std::string huge = s.file("huge.toml", "[log]\nlevel = \"" + std::string(900000, 'x') + "\"\n");
  const Run r = run({kBikesimd, "--config", huge, "--check-config"});
  CHECK(r.status == 78);
  CHECK(has(r, huge + ": log.level = \"xxxx"));
  CHECK(has(r, "(900000 bytes)\": must be one of"));
  CHECK(r.output.size() < 2000);
  const std::string nul = s.file("nul.toml", "[ipc]\nring_path = \"/dev/shm/bikesim-a\\u0000b\"\n");
  const Run n = run({kBikesimd, "--config", nul, "--check-config"});
  CHECK(n.status == 78);
  CHECK(has(n,
            nul + ": ipc.ring_path = \"/dev/shm/bikesim-a\\x00b\": must be a string without NUL characters"));
}

TEST_CASE("bikesim simulate --rig none checks the initial state and the duration as --rig virtual does") {
  for (const std::string rig : {"none", "virtual"}) {
    CAPTURE(rig);
    const std::vector<std::string> base = {kBikesim, "simulate",  "--rig",  rig,
                                           "--out",  "/dev/null", "--quiet"};
    const Run huge = run(with(base, {"--x0-deg", "0,1e300,0,0", "--duration", "0.1"}));
    CHECK(huge.status == 2);
    CHECK(has(huge, "--x0-deg 0,1e+300,0,0: each value must be a finite number in [-1000, 1000]"));
    const Run steer = run(with(base, {"--x0-deg", "0,100,0,0", "--duration", "0.1"}));
    CHECK(steer.status == 2);
    CHECK(has(steer, "the initial steer 100 deg must be below safety.steer_angle_max_deg = 45"));
    for (const std::string d : {"nan", "1e-9", "1e308", "-1", "inf"}) {
      CAPTURE(d);
      const Run r = run(with(base, {"--duration", d}));
      CHECK(r.status == 2);
      CHECK(has(r, "--duration"));
      CHECK(has(r, "must be in [0.001 (one step), 86400] s"));
    }
  }
}

TEST_CASE("bikesim simulate --rig none ends FALLEN when the roll reaches safety.fall_roll_deg") {
  Scratch s;
  const std::string out = s.dir + "/fall.csv";
  // 3 m/s is below the weave speed: the uncontrolled bicycle falls (README: FALLEN after 1.8 s on the virtual
  // rig).
  const Run r = run({kBikesim, "simulate", "--rig", "none", "--speed", "3", "--x0-deg", "5,0,0,0",
                     "--duration", "60", "--out", out});
  REQUIRE(r.status == 0);
  CHECK(has(r, "final state FALLEN"));
  const CsvTable t = read_csv(out);
  REQUIRE(t.rows.size() > 2);
  CHECK(t.rows.size() < 60001);
  const std::size_t last = t.rows.size() - 1;
  CHECK(t.at(last, "state") == 5.0);  // core::RunState::kFallen
  CHECK(t.at(last - 1, "state") == 3.0);
  CHECK(std::abs(t.at(last, "phi_rad")) >= 30.0 * std::numbers::pi / 180.0);
  CHECK(std::abs(t.at(last - 1, "phi_rad")) < 30.0 * std::numbers::pi / 180.0);
}

TEST_CASE("options of the virtual rig with --rig none are refused, not ignored") {
  for (const auto& extra :
       {std::vector<std::string>{"--rider", "balance"}, std::vector<std::string>{"--torque-column", "T_Nm"},
        std::vector<std::string>{"--seed", "7"}}) {
    CAPTURE(extra[0]);
    const Run r =
        run(with({kBikesim, "simulate", "--rig", "none", "--duration", "0.1", "--out", "/dev/null"}, extra));
    CHECK(r.status == 2);
    CHECK(has(r, extra[0] + ": only with --rig virtual"));
  }
}

TEST_CASE("bikesim-rig and bikesim-can-master: a bad command line exits 2 with the usage, a bad config 78") {
  const Run none = run({kRig});
  CHECK(none.status == 2);
  CHECK(has(none, "--can is required"));
  CHECK(has(none, "Usage: "));
  CHECK(has(none, "--fault-script"));
  const Run unknown = run({kMaster, "--bogus"});
  CHECK(unknown.status == 2);
  CHECK(has(unknown, "--bogus"));
  for (const auto& exe : {kRig, kMaster}) {
    CAPTURE(exe);
    Scratch s;
    const std::string bad = s.file("bad.toml", "[rig.can]\ndrive_node_id = 500\n");
    const Run b = run({exe, "--can", "vcan-none", "--config", bad});
    CHECK(b.status == 78);
    CHECK(has(b, "bad configuration: " + bad + ": rig.can.drive_node_id = 500"));
  }
}

TEST_CASE("bikesimctl --ack-timeout-s: NaN, infinities and huge values are refused with the range") {
  for (const std::string v : {"nan", "inf", "1e300", "0", "-1"}) {
    CAPTURE(v);
    const Run r = run({kCtl, "--socket", "/nonexistent/socket", "pause", "--ack-timeout-s", v});
    CHECK(r.status == 2);
    CHECK(has(r, "--ack-timeout-s"));
    CHECK(has(r, "allowed: a finite number in (0, 3600]"));
  }
}

TEST_CASE(
    "output that cannot be written is an error: bikesim model, bikesimctl status and stats to /dev/full") {
  const Run model = run_with_stdout({kBikesim, "model"}, "/dev/full");
  CHECK(model.status == 1);
  CHECK(has(model, "bikesim: cannot write the output to stdout: No space left on device"));
  const Run json = run_with_stdout({kBikesim, "model", "--json"}, "/dev/full");
  CHECK(json.status == 1);

  DaemonFiles files;
  ChildProcess daemon({kBikesimd, "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_path(files.ring, 20s));
  // The ring exists before the loop runs (start-up pre-faults memory): wait until status shows it RUNNING.
  const std::string status_file = files.dir + "/status.txt";
  bool ready = false;
  for (int i = 0; i < 600 && !ready; ++i) {
    ready = run_with_stdout({kCtl, "--ring", files.ring, "status"}, status_file).status == 0 &&
            read_file(status_file).find("RUNNING") != std::string::npos;
    if (!ready) std::this_thread::sleep_for(100ms);
  }
  REQUIRE_MESSAGE(ready, read_file(files.log));
  for (const std::string cmd : {"status", "stats"}) {
    CAPTURE(cmd);
    const std::vector<std::string> argv = {kCtl, "--ring", files.ring, cmd};
    const Run ok = run_with_stdout(argv, "/dev/null");
    CHECK_MESSAGE(ok.status == 0, ok.output);
    const Run full = run_with_stdout(argv, "/dev/full");
    CHECK(full.status == 1);
    CHECK(has(full, "bikesimctl: cannot write the output to stdout: No space left on device"));
  }
  daemon.signal(SIGTERM);
  const auto stopped = daemon.wait_for(60s);
  CHECK_MESSAGE(stopped == 0, read_file(files.log));
}

TEST_CASE("a control command whose reply cannot be written exits with its outcome and says it on stderr") {
  DaemonFiles files;
  ChildProcess daemon({kBikesimd, "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_text(files.log, "ready: loop running", 30s));
  const std::vector<std::string> pause = {kCtl, "--socket", files.socket, "pause"};
  const Run applied = run_with_stdout(pause, "/dev/full");
  CHECK_MESSAGE(applied.status == 0, applied.output);
  CHECK(has(applied,
            "bikesimctl: could not write the reply to stdout (No space left on device); the command was "
            "applied (cycle "));
  const Run again = run_with_stdout(pause, "/dev/full");  // already paused
  CHECK_MESSAGE(again.status == 8, again.output);
  CHECK(has(again,
            "could not write the reply to stdout (No space left on device); the command changed nothing"));
  const Run json = run_with_stdout({kCtl, "--socket", files.socket, "--json", "resume"}, "/dev/full");
  CHECK_MESSAGE(json.status == 0, json.output);
  CHECK(has(json, "the command was applied (cycle "));
  // Read-only: the output is the product, so a write error stays an error.
  const Run status = run_with_stdout({kCtl, "--ring", files.ring, "status"}, "/dev/full");
  CHECK(status.status == 1);
  CHECK(has(status, "bikesimctl: cannot write the output to stdout: No space left on device"));
  daemon.signal(SIGTERM);
  CHECK_MESSAGE(daemon.wait_for(60s) == 0, read_file(files.log));
}

TEST_CASE(
    "a protocol file that is a device, a FIFO, a directory, missing or too large: exit 2 at once, no "
    "output") {
  Scratch s;
  const std::string big = s.dir + "/big.toml";
  { std::ofstream(big) << "# nothing\n"; }
  std::filesystem::resize_file(big, (1u << 20) + 1);  // sparse: one byte above the limit
  const std::vector<std::pair<std::string, std::string>> cases = {{"/dev/zero", "is a character device"},
                                                                  {s.fifo(), "is a FIFO"},
                                                                  {s.directory(), "is a directory"},
                                                                  {s.dir + "/missing.toml", "does not exist"},
                                                                  {big, "is too large"}};
  for (const auto& [path, why] : cases) {
    CAPTURE(path);
    const std::string out = s.dir + "/run";
    for (const auto& argv : {std::vector<std::string>{kBikesim, "simulate", "--protocol", path, "--out", out},
                             std::vector<std::string>{kBikesim, "sweep", "--protocol", path, "--out", out}}) {
      CAPTURE(argv[1]);
      const Run r = run(argv);
      CHECK(r.status == 2);
      CHECK(has(r, path + ": protocol file " + why));
      CHECK(has(r, "allowed: a regular file of at most 1048576 bytes"));
      CHECK_FALSE(std::filesystem::exists(out));  // refused before anything started
    }
  }
}

TEST_CASE("bikesimd --duration: below one cycle (it ran forever), NaN, infinite or beyond a year: exit 2") {
  DaemonFiles files;
  for (const std::string d : {"1e-9", "0.0004"}) {
    CAPTURE(d);
    const Run r = run({kBikesimd, "--config", files.config, "--duration", d});
    CHECK(r.status == 2);
    CHECK(has(r, "bikesimd: --duration "));
    CHECK(has(r,
              "shorter than one cycle; allowed: 0 (until a signal or shutdown) or a finite number in [0.001 "
              "(one cycle at loop.rate_hz = 1000), 31536000] s"));
    CHECK_FALSE(std::filesystem::exists(files.ring));  // refused before anything started
  }
  for (const std::string d : {"nan", "inf", "1e308", "-1"}) {
    CAPTURE(d);
    const Run r = run({kBikesimd, "--config", files.config, "--duration", d});
    CHECK(r.status == 2);
    CHECK(has(r, "--duration: " + d + " is not allowed; allowed: a finite number in [0, 31536000]"));
    CHECK_FALSE(std::filesystem::exists(files.ring));
  }
}

TEST_CASE("bikesimctl: NaN, infinite and huge numbers are refused with the range (exit 2), not run forever") {
  const std::vector<std::vector<std::string>> cases = {{"record", "/tmp/never.csv", "--duration"},
                                                       {"record", "/tmp/never.csv", "--wait"},
                                                       {"watch", "--rate-hz"},
                                                       {"--max-heartbeat-age-s"},
                                                       {"pose", "--timeout-s"},
                                                       {"pose", "--max-age-ms"},
                                                       {"dds-status", "--timeout-s"},
                                                       {"calibrate", "torque-zero", "--duration-s"}};
  for (const auto& c : cases) {
    for (const std::string v : {"nan", "inf", "1e308"}) {
      std::vector<std::string> argv = {kCtl, "--ring", "/nonexistent/ring", "--socket",
                                       "/nonexistent/socket"};
      argv.insert(argv.end(), c.begin(), c.end());
      argv.push_back(v);
      if (c.size() == 1) argv.push_back("status");
      std::string line;
      for (const auto& a : argv) line += a + " ";
      CAPTURE(line);
      const Run r = run(argv);
      CHECK(r.status == 2);
      CHECK(has(r, c.back()));
      CHECK(has(r, v + " is not allowed; allowed: a finite number in "));
    }
  }
}

TEST_CASE(
    "bikesim-rig and bikesim-can-master: NaN, infinite, huge and negative numbers are refused with the "
    "range") {
  struct Case {
    std::string tool, option;
    bool negative_allowed;
  };
  const std::vector<Case> cases = {{kRig, "--duration-s", false},
                                   {kRig, "--speed-mps", true},
                                   {kMaster, "--cycles", false},
                                   {kMaster, "--rate-radps", true},
                                   {kMaster, "--sine-amplitude-radps", false},
                                   {kMaster, "--sine-hz", false},
                                   {kMaster, "--speed-mps", false},
                                   {kMaster, "--roll0-deg", true}};
  for (const auto& c : cases) {
    for (const std::string v : {"nan", "inf", "-inf", "1e308", "-1"}) {
      if (v == "-1" && c.negative_allowed) continue;
      CAPTURE(c.tool);
      CAPTURE(c.option);
      CAPTURE(v);
      // Refused before any CAN interface is opened (none exists here).
      const Run r = run({c.tool, "--can", "nosuchcan0", c.option, v});
      CHECK(r.status == 2);
      CHECK(has(r, c.option + ": " + v + " is not allowed; allowed: a finite number in "));
    }
  }
}

TEST_CASE("bikesimctl record --duration below one cycle is refused (exit 2) and writes no file") {
  DaemonFiles files;
  ChildProcess daemon({kBikesimd, "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_text(files.log, "ready: loop running", 30s));
  const std::string csv = files.dir + "/short.csv";
  const Run r = run({kCtl, "--ring", files.ring, "record", csv, "--duration", "1e-9"});
  CHECK(r.status == 2);
  CHECK(has(r,
            "--duration 1e-09 is shorter than one cycle of the daemon (0.001 s); allowed: 0 (until Ctrl-C) "
            "or at least one cycle"));
  CHECK_FALSE(std::filesystem::exists(csv));
  const Run one = run({kCtl, "--ring", files.ring, "record", csv, "--duration", "0.001"});
  CHECK_MESSAGE(one.status == 0, one.output);
  CHECK(read_csv(csv).rows.size() == 1);
  daemon.signal(SIGTERM);
  CHECK_MESSAGE(daemon.wait_for(60s) == 0, read_file(files.log));
}

TEST_CASE("bikesimd --check-config and bikesim-can-decode report output that cannot be written (exit 1)") {
  DaemonFiles files;
  const Run ok = run_with_stdout({kBikesimd, "--config", files.config, "--check-config"}, "/dev/null");
  CHECK_MESSAGE(ok.status == 0, ok.output);
  const Run full = run_with_stdout({kBikesimd, "--config", files.config, "--check-config"}, "/dev/full");
  CHECK(full.status == 1);
  CHECK(has(full, "bikesimd: cannot write the output to stdout: No space left on device"));
  Scratch s;
  const std::string log = s.file("bus.log", "(1.000000) vcan0 080#\n");
  const std::string decode = kBin + "/tools/bikesim-rig/bikesim-can-decode";
  const Run decoded = run_with_stdout({decode, log}, "/dev/null");
  CHECK_MESSAGE(decoded.status == 0, decoded.output);
  const Run lost = run_with_stdout({decode, log}, "/dev/full");
  CHECK(lost.status == 1);
  CHECK(has(lost, "bikesim-can-decode: cannot write the output to stdout: No space left on device"));
}

#if defined(BIKESIM_HAVE_BRIDGE)
TEST_CASE("bikesim-bridge: NaN, infinite and huge rates and timeouts are refused with the range (exit 2)") {
  // Through netns-run: without the check the bridge would serve (in a namespace with only lo) until killed.
  const std::string netns = std::string(BIKESIM_SOURCE_DIR) + "/tests/support/netns-run";
  const std::string bridge = kBin + "/tools/bikesim-bridge/bikesim-bridge";
  for (const std::string option : {"--cycle-rate-hz", "--pose-rate-hz", "--stall-timeout-s"}) {
    for (const std::string v : {"nan", "inf", "1e308"}) {
      CAPTURE(option);
      CAPTURE(v);
      const Run r = run({netns, bridge, "--source", "ring", "--ring", "/nonexistent/ring", option, v});
      CHECK(r.status == 2);
      CHECK(has(r, option + ": " + v + " is not allowed; allowed: a finite number in "));
    }
  }
}
#endif

TEST_CASE("a drop-in *.toml that is a FIFO, a device or a directory is refused with exit 78, not skipped") {
  Scratch s;
  const std::string config = s.file("c.toml", "[dds]\nenabled = false\n");
  const std::string drop_ins = config + ".d";
  for (const std::string kind : {"fifo", "device", "directory"}) {
    CAPTURE(kind);
    std::filesystem::remove_all(drop_ins);
    std::filesystem::create_directories(drop_ins);
    const std::string path = drop_ins + "/50-" + kind + ".toml";
    if (kind == "fifo") REQUIRE(::mkfifo(path.c_str(), 0600) == 0);
    if (kind == "device") std::filesystem::create_symlink("/dev/zero", path);
    if (kind == "directory") std::filesystem::create_directories(path);
    const Run r = run({kBikesimd, "--config", config, "--check-config"});
    CHECK(r.status == 78);
    CHECK(has(r, path + ": drop-in file is "));
  }
}
