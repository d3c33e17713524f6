// Truncating or replacing the live ring file of a running bikesimd (issue 10 item 1: truncation killed it
// with SIGBUS, the motor driven, and `record` died with it): the daemon runs on and recreates a truncated
// ring, `record` stops with a clear message and keeps every row it wrote, and `bikesimctl status` finds the
// new ring; a file renamed over the path is refused by readers and left alone. Real processes, real files,
// real signals.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "daemon_fixture.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;

namespace {

struct CtlRun {
  int code = -1;  // -1: still running after 10 s
  std::string output;
};

// bikesimctl ARGS... as a process; its exit code and output.
CtlRun ctl_run(const DaemonFiles& files, const std::string& name, const std::vector<std::string>& args) {
  const std::string log = files.dir + "/" + name + ".log";
  std::vector<std::string> argv{bikesimctl_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess p(argv, {}, log);
  const auto rc = p.wait_for(10s);
  return {rc.value_or(-1), read_file(log)};
}

// SIGTERM and the clean stop: exit 0, the drive disabled.
void stop_cleanly(ChildProcess& daemon, const DaemonFiles& files) {
  daemon.signal(SIGTERM);
  const auto daemon_rc = daemon.wait_for(10s);
  REQUIRE(daemon_rc.has_value());
  CHECK(*daemon_rc == 0);
  CHECK(contains(read_file(files.log), "motor stopped, drive disabled"));
}

}  // namespace

TEST_CASE(
    "truncating the live ring: the daemon runs on with a new ring, record stops and keeps what it wrote") {
  DaemonFiles files;
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_text(files.log, "ready: loop running", 30s));
  const std::string csv = files.dir + "/run.csv";
  const std::string record_log = files.dir + "/record.log";
  ChildProcess record(
      {bikesimctl_path(), "--ring", files.ring, "--socket", files.socket, "record", csv, "--duration", "60"},
      {}, record_log);
  REQUIRE(wait_for_text(record_log, "recording", 10s));
  std::this_thread::sleep_for(500ms);
  std::filesystem::resize_file(files.ring, 0);

  const auto record_status = record.wait_for(10s);
  REQUIRE(record_status.has_value());
  CHECK(*record_status == 1);
  const std::string rec = read_file(record_log);
  CHECK(contains(rec, "truncated under the recording"));
  CHECK(contains(rec, "what was recorded is kept"));
  // Every row it wrote is complete: as many fields as the header.
  std::istringstream lines(read_file(csv));
  std::string header, line;
  REQUIRE(std::getline(lines, header));
  const auto fields = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  while (std::getline(lines, line)) {
    CHECK(std::count(line.begin(), line.end(), ',') == fields);
    ++rows;
  }
  CHECK(rows > 100);

  REQUIRE_FALSE(daemon.wait_for(0ms).has_value());  // still running
  REQUIRE(wait_for_text(files.log, "was truncated by another process", 5s));
  CHECK(contains(read_file(files.log), "a new ring file"));
  CHECK(std::filesystem::file_size(files.ring) > 0);
  const CtlRun status = ctl_run(files, "status", {"--ring", files.ring, "--socket", files.socket, "status"});
  CHECK(status.code == 0);
  CHECK(contains(status.output, "RUNNING"));
  stop_cleanly(daemon, files);
}

TEST_CASE(
    "replacing the live ring's path (a rename over it): the daemon runs on and obeys, readers refuse the "
    "other file, and the daemon leaves it in place at exit") {
  DaemonFiles files;
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_text(files.log, "ready: loop running", 30s));
  const std::string other = files.ring + ".other";  // same file system: rename(2) replaces the path at once
  { std::ofstream(other) << "not a ring\n"; }
  REQUIRE(std::rename(other.c_str(), files.ring.c_str()) == 0);

  const CtlRun status = ctl_run(files, "status", {"--ring", files.ring, "status"});
  CHECK(status.code == 1);
  CHECK(contains(status.output, "not a ring"));
  const CtlRun pause = ctl_run(files, "pause", {"--ring", files.ring, "--socket", files.socket, "pause"});
  CHECK_MESSAGE(pause.code == 0, pause.output);
  CHECK(contains(pause.output, "pause: applied by the loop"));
  stop_cleanly(daemon, files);
  CHECK(read_file(files.ring) == "not a ring\n");  // not ours: never removed
}
