// Truncating the live ring file of a running bikesimd (issue: it used to die of SIGBUS with the motor driven,
// and `record` died with it): the daemon runs on and recreates the ring, `record` stops with a clear message
// and keeps every row it wrote, and `bikesimctl status` finds the new ring. Real processes, real files, real
// signals.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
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
