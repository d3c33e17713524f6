// bikesimd as a real process: exit codes, --check-config, SIGTERM, and the sd_notify protocol (READY,
// WATCHDOG; no watchdog pings while the RT loop is stalled).
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>

#include "daemon_fixture.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;

TEST_CASE("a bad config exits 78 (EX_CONFIG) naming the key, its value and the allowed range") {
  DaemonFiles files;
  {
    std::ofstream f(files.config);
    f << "[loop]\npriority = 0\n";
  }
  const ProgramRun d = run_program({bikesimd_path(), "--config", files.config}, 30s, "bikesimd");
  CHECK(d.status == 78);
  CHECK(contains(d.output, "loop.priority"));
  CHECK(contains(d.output, "[1, 99]"));
}

TEST_CASE("--check-config validates and prints the effective configuration") {
  DaemonFiles files;
  const ProgramRun d =
      run_program({bikesimd_path(), "--config", files.config, "--check-config"}, 30s, "bikesimd");
  CHECK(d.status == 0);
  CHECK(contains(d.output, "valid"));
  CHECK(contains(d.output, "loop.rate_hz = 1000"));
  CHECK(contains(d.output, "run.speed_mps = 5"));
}

TEST_CASE("SIGTERM stops the daemon cleanly: exit 0, drive disabled, ring and socket removed") {
  DaemonFiles files;
  NotifySocket notify(files.dir + "/notify.sock");
  ChildProcess d({bikesimd_path(), "--config", files.config}, {"NOTIFY_SOCKET=" + files.dir + "/notify.sock"},
                 files.log);
  // READY=1 only after the rig is enabled and the loop runs.
  bool ready = false;
  for (int i = 0; i < 300 && !ready; ++i)
    for (const auto& m : notify.collect(100ms)) ready = ready || contains(m.text, "READY=1");
  REQUIRE(ready);
  CHECK(std::filesystem::exists(files.ring));
  CHECK(std::filesystem::exists(files.socket));
  for (int i = 0; i < 3; ++i) notify.collect(100ms);
  d.signal(SIGTERM);
  const auto status = d.wait_for(10s);
  REQUIRE(status.has_value());
  CHECK(*status == 0);
  const std::string log = read_file(files.log);
  CHECK(contains(log, "stopped by signal 15"));
  CHECK(contains(log, "drive disabled"));
  CHECK_FALSE(std::filesystem::exists(files.ring));
  CHECK_FALSE(std::filesystem::exists(files.socket));
}

TEST_CASE("sd_notify: READY=1 and WATCHDOG=1 while the loop runs, no WATCHDOG=1 once the loop is stalled") {
  DaemonFiles files;
  const std::string sock = files.dir + "/notify.sock";
  NotifySocket notify(sock);
  SUBCASE("running loop pings") {
    ChildProcess d({bikesimd_path(), "--config", files.config, "--duration", "3"},
                   {"NOTIFY_SOCKET=" + sock, "WATCHDOG_USEC=200000"}, files.log);
    // Keep draining the socket until the daemon exits: like systemd, or sd_notify blocks once the datagram
    // queue (net.unix.max_dgram_qlen = 10) is full.
    std::vector<NotifySocket::Message> messages;
    std::optional<int> status;
    for (int i = 0; i < 300 && !status; ++i) {
      for (auto& m : notify.collect(100ms)) messages.push_back(m);
      status = d.wait_for(1ms);
    }
    const auto count = [&](const char* what) {
      return std::count_if(messages.begin(), messages.end(),
                           [&](const auto& m) { return contains(m.text, what); });
    };
    INFO("daemon log:\n", read_file(files.log));
    CHECK(count("READY=1") == 1);
    CHECK(count("WATCHDOG=1") >= 3);
    CHECK(count("STATUS=") >= 1);
    CHECK(status.value_or(-1) == 0);
  }
  SUBCASE("stalled loop stops pinging (so systemd's WatchdogSec kills it)") {
    ChildProcess d({bikesimd_path(), "--config", files.config},
                   {"NOTIFY_SOCKET=" + sock, "WATCHDOG_USEC=200000", "BIKESIM_TEST_STALL_AT_CYCLE=300"},
                   files.log);
    std::vector<NotifySocket::Message> messages;
    std::chrono::steady_clock::time_point ready_at{};
    for (int i = 0; i < 300 && ready_at == std::chrono::steady_clock::time_point{}; ++i) {
      for (const auto& m : notify.collect(100ms)) {
        messages.push_back(m);
        if (contains(m.text, "READY=1")) ready_at = m.at;
      }
    }
    REQUIRE(ready_at != std::chrono::steady_clock::time_point{});
    // The loop hangs at cycle 300 (>= 0.3 s after READY). Watch until 3 s after READY.
    while (std::chrono::steady_clock::now() - ready_at < 3000ms)
      for (const auto& m : notify.collect(100ms)) messages.push_back(m);
    int while_running = 0, after_two_seconds = 0;
    for (const auto& m : messages) {
      if (!contains(m.text, "WATCHDOG=1")) continue;
      if (m.at - ready_at < 1000ms) ++while_running;
      if (m.at - ready_at >= 2000ms) ++after_two_seconds;
    }
    CHECK(while_running >= 1);  // it pinged while the loop ran
    CHECK(d.running());         // the process is alive: only the loop is stuck
    CHECK(after_two_seconds == 0);
    d.signal(SIGKILL);
  }
}

namespace {
// Starts bikesimd and waits for READY=1 (the rig enabled, the loop running).
bool start_until_ready(ChildProcess& d, NotifySocket& notify) {
  for (int i = 0; i < 300; ++i)
    for (const auto& m : notify.collect(100ms))
      if (contains(m.text, "READY=1")) return true;
  (void)d;
  return false;
}
}  // namespace

TEST_CASE(
    "every terminating signal goes through the clean stop: exit 0, drive disabled, ring and socket removed") {
  for (int sig : {SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGXCPU, SIGRTMIN + 3}) {
    CAPTURE(sig);
    DaemonFiles files;
    NotifySocket notify(files.dir + "/notify.sock");
    ChildProcess d({bikesimd_path(), "--config", files.config},
                   {"NOTIFY_SOCKET=" + files.dir + "/notify.sock"}, files.log);
    REQUIRE(start_until_ready(d, notify));
    d.signal(sig);
    const auto status = d.wait_for(10s);
    REQUIRE(status.has_value());
    CHECK(*status == 0);
    const std::string log = read_file(files.log);
    CHECK(contains(log, "stopped by signal " + std::to_string(sig)));
    CHECK(contains(log, "motor stopped, drive disabled"));
    CHECK_FALSE(std::filesystem::exists(files.ring));
    CHECK_FALSE(std::filesystem::exists(files.socket));
  }
}

TEST_CASE("SIGPIPE is ignored (a write to a closed peer returns EPIPE), the daemon keeps running") {
  DaemonFiles files;
  NotifySocket notify(files.dir + "/notify.sock");
  ChildProcess d({bikesimd_path(), "--config", files.config}, {"NOTIFY_SOCKET=" + files.dir + "/notify.sock"},
                 files.log);
  REQUIRE(start_until_ready(d, notify));
  d.signal(SIGPIPE);
  CHECK_FALSE(d.wait_for(1s).has_value());  // still running
  CHECK(std::filesystem::exists(files.ring));
  d.signal(SIGTERM);
  const auto status = d.wait_for(10s);
  REQUIRE(status.has_value());
  CHECK(*status == 0);
  CHECK(contains(read_file(files.log), "motor stopped, drive disabled"));
}
