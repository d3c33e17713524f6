// End to end with real processes: bikesimd on the virtual rig + `bikesimctl record` from the shared-memory
// ring + control commands over the Unix socket (perturb; malformed lines answered with errors, connection
// kept).
#include <doctest/doctest.h>
#include <sys/socket.h>

#include <cmath>

#include "csv_table.hpp"
#include "daemon_fixture.hpp"
#include "unix_socket.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;

namespace {

// One request line -> one answer line on the daemon's control socket.
class ControlConnection {
 public:
  explicit ControlConnection(const std::string& path) : fd_(connect_unix(path)) {
    REQUIRE(fd_ >= 0);
    timeval tv{5, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  ~ControlConnection() { ::close(fd_); }
  std::string request(const std::string& line) { return request_line(fd_, line); }

 private:
  int fd_ = -1;
};

}  // namespace

TEST_CASE("bikesimd 10 s + bikesimctl record: 10 000 consecutive cycles, a perturbation shows as T_phi") {
  DaemonFiles files;
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_path(files.socket, 60s));
  const std::string csv = files.dir + "/record.csv";
  const std::string record_log = files.dir + "/record.log";
  ChildProcess record({bikesimctl_path(), "--ring", files.ring, "record", csv, "--duration", "10"}, {},
                      record_log);
  std::this_thread::sleep_for(2s);
  {
    ChildProcess perturb({bikesimctl_path(), "--socket", files.socket, "--ring", files.ring, "perturb",
                          "--roll", "--amplitude-nm", "20", "--duration-s", "0.1"});
    CHECK(perturb.wait_for(30s).value_or(-1) == 0);
  }
  const auto record_status = record.wait_for(60s);
  INFO("record: ", read_file(record_log));
  REQUIRE(record_status.has_value());
  CHECK(*record_status == 0);  // non-zero if any sample was lost to laps

  const CsvTable t = read_csv(csv);
  CHECK(t.rows.size() >= 9999);
  CHECK(t.rows.size() <= 10001);
  const std::size_t cycle = t.column("cycle"), t_phi = t.column("T_phi_Nm");
  std::size_t gaps = 0, pushed = 0;
  for (std::size_t i = 1; i < t.rows.size(); ++i)
    gaps += t.rows[i][cycle] != t.rows[i - 1][cycle] + 1 ? 1 : 0;
  for (const auto& row : t.rows) pushed += row[t_phi] == 20.0 ? 1 : 0;
  CHECK(gaps == 0);
  CHECK(pushed == 100);  // 0.1 s at 1 kHz

  // Malformed input gets a clear error and the connection stays usable.
  ControlConnection control(files.socket);
  CHECK(control.request("{not json").find("\"ok\":false") != std::string::npos);
  CHECK(control.request("{\"cmd\":\"fly\"}").find("\"ok\":false") != std::string::npos);
  const std::string out_of_range = control.request("{\"cmd\":\"set_speed\",\"speed_mps\":99}");
  CHECK(out_of_range.find("\"ok\":false") != std::string::npos);
  CHECK(out_of_range.find("speed_mps") != std::string::npos);
  CHECK(control.request("{\"cmd\":\"status\"}").find("\"ok\":true") != std::string::npos);

  daemon.signal(SIGTERM);
  CHECK(daemon.wait_for(20s).value_or(-1) == 0);
}

TEST_CASE("the shutdown command stops the daemon cleanly (exit 0)") {
  DaemonFiles files;
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_path(files.socket, 60s));
  std::this_thread::sleep_for(500ms);
  ChildProcess shutdown({bikesimctl_path(), "--socket", files.socket, "--ring", files.ring, "shutdown"});
  shutdown.wait_for(30s);
  CHECK(daemon.wait_for(20s).value_or(-1) == 0);
  CHECK(read_file(files.log).find("motor stopped, drive disabled") != std::string::npos);
}
