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

#include "daemon_fixture.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;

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
  const std::string status_log = files.dir + "/status.log";
  ChildProcess status({bikesimctl_path(), "--ring", files.ring, "--socket", files.socket, "status"}, {},
                      status_log);
  const auto status_rc = status.wait_for(10s);
  REQUIRE(status_rc.has_value());
  CHECK(*status_rc == 0);
  CHECK(contains(read_file(status_log), "RUNNING"));

  daemon.signal(SIGTERM);
  const auto daemon_rc = daemon.wait_for(10s);
  REQUIRE(daemon_rc.has_value());
  CHECK(*daemon_rc == 0);
  CHECK(contains(read_file(files.log), "drive disabled"));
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

  const std::string status_log = files.dir + "/status.log";
  ChildProcess status({bikesimctl_path(), "--ring", files.ring, "status"}, {}, status_log);
  const auto status_rc = status.wait_for(10s);
  REQUIRE(status_rc.has_value());
  CHECK(*status_rc == 1);
  CHECK(contains(read_file(status_log), "not a ring"));
  const std::string pause_log = files.dir + "/pause.log";
  ChildProcess pause({bikesimctl_path(), "--ring", files.ring, "--socket", files.socket, "pause"}, {},
                     pause_log);
  CHECK_MESSAGE(pause.wait_for(10s).value_or(-1) == 0, read_file(pause_log));
  CHECK(contains(read_file(pause_log), "pause: applied by the loop"));

  daemon.signal(SIGTERM);
  const auto daemon_rc = daemon.wait_for(10s);
  REQUIRE(daemon_rc.has_value());
  CHECK(*daemon_rc == 0);
  CHECK(contains(read_file(files.log), "motor stopped, drive disabled"));
  CHECK(read_file(files.ring) == "not a ring\n");  // not ours: never removed
}
