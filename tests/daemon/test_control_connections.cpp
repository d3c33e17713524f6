// The control socket of a real bikesimd under abuse (issue 10, items 2, 8, 13): idle connections cannot lock
// out the operator and are closed after the idle timeout; limits hold per user; when descriptors run out
// every client still gets an answer and the control thread does not spin; a connection flood costs a bounded
// number of log lines. Everything is counted (connections, answers, poll wake-ups, log lines), nothing is
// timed.
#include <doctest/doctest.h>
#include <grp.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "daemon_fixture.hpp"
#include "skip.hpp"
#include "unix_socket.hpp"

using namespace bikesim::test;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// Long enough that no connection of these tests is closed as idle while the test still counts on it (a slow
// machine must not change what is counted).
const std::string kLongIdle = "control_idle_timeout_s = 600\n";

struct Sockets {
  std::vector<int> fds;
  ~Sockets() { close_all(); }
  void close_all() {
    for (int fd : fds) ::close(fd);
    fds.clear();
  }
};

// What each socket received up to its first '\n' (or to EOF), waiting at most `guard` for all of them
// together (a hang guard, not a measured time). `eof[i]`: the daemon closed socket i.
struct Received {
  std::vector<std::string> lines;
  std::vector<bool> eof;
  [[nodiscard]] std::size_t count_lines(const std::string& part) const {
    return static_cast<std::size_t>(
        std::count_if(lines.begin(), lines.end(), [&](const std::string& l) { return contains(l, part); }));
  }
};
Received receive(const std::vector<int>& fds, bool until_eof, std::chrono::seconds guard) {
  Received r;
  r.lines.assign(fds.size(), "");
  r.eof.assign(fds.size(), false);
  std::vector<bool> done(fds.size(), false);
  const auto until = std::chrono::steady_clock::now() + guard;
  while (std::chrono::steady_clock::now() < until) {
    std::vector<pollfd> p;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < fds.size(); ++i)
      if (!done[i]) {
        p.push_back({fds[i], POLLIN, 0});
        index.push_back(i);
      }
    if (p.empty()) break;
    if (::poll(p.data(), p.size(), 100) <= 0) continue;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (p[k].revents == 0) continue;
      const std::size_t i = index[k];
      char buf[4096];
      const ssize_t n = ::recv(fds[i], buf, sizeof(buf), MSG_DONTWAIT);
      if (n <= 0) {
        r.eof[i] = n == 0 || errno == ECONNRESET;
        done[i] = r.eof[i];
        continue;
      }
      r.lines[i].append(buf, static_cast<std::size_t>(n));
      if (!until_eof && contains(r.lines[i], "\n")) done[i] = true;
    }
  }
  for (auto& l : r.lines) l = l.substr(0, l.find('\n'));
  return r;
}

// One request on a fresh connection; the parsed answer (null if none came).
json request(const std::string& socket, const std::string& line) {
  Sockets s;
  const int fd = connect_unix(socket);
  if (fd < 0) return nullptr;
  s.fds.push_back(fd);
  const std::string out = line + "\n";
  if (::send(fd, out.data(), out.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(out.size())) return nullptr;
  const Received r = receive(s.fds, false, 10s);
  return json::parse(r.lines[0], nullptr, false);
}

json control_status(const std::string& socket) {
  const json j = request(socket, R"({"cmd":"status"})");
  return j.is_object() && j.contains("control") ? j["control"] : json(nullptr);
}

// Starts bikesimd on the virtual rig and waits until its status says RUNNING.
bool wait_running(const DaemonFiles& files) {
  if (!wait_for_path(files.socket, 60s)) return false;
  for (int i = 0; i < 300; ++i) {
    const json j = request(files.socket, R"({"cmd":"status"})");
    if (j.is_object() && j.value("state", "") == "RUNNING") return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

int run_ctl(const DaemonFiles& files, const std::string& command) {
  ChildProcess ctl({bikesimctl_path(), "--socket", files.socket, "--ring", files.ring, command}, {},
                   files.dir + "/ctl-" + command + ".log");
  return ctl.wait_for(30s).value_or(-1);
}

// Opens `n` connections that never send anything; returns once the daemon has accepted them all (a status
// request queued behind them was answered).
void open_idle(Sockets& s, const std::string& socket, int n) {
  for (int i = 0; i < n; ++i) {
    const int fd = connect_unix(socket);
    REQUIRE(fd >= 0);
    s.fds.push_back(fd);
  }
  REQUIRE(request(socket, R"({"cmd":"status"})").is_object());
}

std::size_t count_log_lines(const std::string& log, const std::string& part) {
  std::istringstream in(log);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += contains(line, part) ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("20 idle connections from one user do not lock out pause and shutdown") {
  DaemonFiles files("", kLongIdle);
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_running(files));
  Sockets idle;
  open_idle(idle, files.socket, 20);
  const json before = control_status(files.socket);
  INFO("control: ", before.dump());
  CHECK(before.is_object());
  // The per-user limit, not the 16 in all: the server serves hang-ups before it accepts, so the status
  // connections of wait_running and open_idle, closed before the next connect, hold no slot.
  CHECK(before.value("regular", 0) == 8);
  // The 4 probation slots, counting this status request's own connection.
  CHECK(before.value("probation", 0) == 4);
  CHECK(before.value("evicted", 0) >= 8);
  // On probation, commands that move the rig are refused, and say so.
  const json resume = request(files.socket, R"({"cmd":"resume"})");
  CHECK(resume.value("ok", true) == false);
  CHECK(contains(resume.value("error", ""), "may only send shutdown, pause or status"));
  CHECK(run_ctl(files, "pause") == 0);
  CHECK(request(files.socket, R"({"cmd":"status"})").value("state", "") == "PAUSED");
  CHECK(run_ctl(files, "shutdown") == 0);
  CHECK(daemon.wait_for(20s).value_or(-1) == 0);
  CHECK(contains(read_file(files.log), "motor stopped, drive disabled"));
}

TEST_CASE("idle connections are closed after the idle timeout, each told why") {
  DaemonFiles files("", "control_idle_timeout_s = 1\n");
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_running(files));
  Sockets idle;
  for (int i = 0; i < 11; ++i) idle.fds.push_back(connect_unix(files.socket));  // 8 regular + 3 on probation
  const Received r = receive(idle.fds, true, 60s);
  CHECK(std::count(r.eof.begin(), r.eof.end(), true) == 11);
  CHECK(r.count_lines("no complete request line within 1 s") == 11);
  const json after = control_status(files.socket);
  INFO("control: ", after.dump());
  REQUIRE(after.is_object());
  CHECK(after["idle_closed"] == 11);
  CHECK(after["regular"] == 1);  // the status request's own connection
  daemon.signal(SIGTERM);
  CHECK(daemon.wait_for(20s).value_or(-1) == 0);
}

TEST_CASE("the per-user limit is per user: another uid gets its own 8 connections") {
  if (::geteuid() != 0) return bikesim::test::skip_test("needs root to run a client as uid 65534");
  DaemonFiles files("", kLongIdle);
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_running(files));
  struct stat st {};
  REQUIRE(::stat(files.socket.c_str(), &st) == 0);
  Sockets mine;
  open_idle(mine, files.socket, 10);  // 8 regular + 2 on probation
  int to_parent[2], to_child[2];
  REQUIRE(::pipe(to_parent) == 0);
  REQUIRE(::pipe(to_child) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // uid 65534 in the socket's group only: 8 idle connections, then a status request on a ninth.
    ::close(to_parent[0]);
    ::close(to_child[1]);  // else the read below never sees the parent's close
    const gid_t gid = st.st_gid;
    if (::setgroups(1, &gid) != 0 || ::setresgid(gid, gid, gid) != 0 || ::setresuid(65534, 65534, 65534) != 0)
      ::_exit(3);
    std::vector<int> fds;
    for (int i = 0; i < 8; ++i) fds.push_back(connect_unix(files.socket));
    const std::string answer = request(files.socket, R"({"cmd":"status"})").dump() + "\n";
    [[maybe_unused]] auto n = ::write(to_parent[1], answer.data(), answer.size());
    char c = 0;
    n = ::read(to_child[0], &c, 1);  // hold the connections until the parent has looked
    ::_exit(0);
  }
  ::close(to_parent[1]);
  ::close(to_child[0]);
  std::string answer;
  char c = 0;
  while (::read(to_parent[0], &c, 1) == 1 && c != '\n') answer += c;
  const json j = json::parse(answer, nullptr, false);
  INFO("status answered to uid 65534: ", answer);
  REQUIRE(j.is_object());
  REQUIRE(j.contains("control"));
  // uid 0 holds its 8 (7 if a closed status connection still held one when they came), uid 65534 its own 8.
  CHECK(j["control"]["regular_per_uid"]["0"] >= 7);
  CHECK(j["control"]["regular_per_uid"]["0"] <= 8);
  CHECK(j["control"]["regular_per_uid"]["65534"] == 8);
  ::close(to_child[1]);
  ::close(to_parent[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  daemon.signal(SIGTERM);
  CHECK(daemon.wait_for(20s).value_or(-1) == 0);
}

TEST_CASE("out of file descriptors: every client gets an answer and the control thread does not spin") {
  DaemonFiles files("", kLongIdle);
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_running(files));
  // Leave the daemon two descriptors to spare (like `prlimit --nofile=N`, on the running process).
  const auto in_use =
      std::distance(std::filesystem::directory_iterator("/proc/" + std::to_string(daemon.pid()) + "/fd"),
                    std::filesystem::directory_iterator{});
  rlimit original{}, tight{};
  REQUIRE(::prlimit(daemon.pid(), RLIMIT_NOFILE, nullptr, &original) == 0);
  tight.rlim_cur = static_cast<rlim_t>(in_use + 2);
  tight.rlim_max = original.rlim_max;
  REQUIRE(::prlimit(daemon.pid(), RLIMIT_NOFILE, &tight, nullptr) == 0);
  const json before = control_status(files.socket);  // (uses one of the two, then frees it)
  Sockets clients;
  for (int i = 0; i < 10; ++i) {
    const int fd = connect_unix(files.socket);
    REQUIRE(fd >= 0);
    clients.fds.push_back(fd);
  }
  for (int fd : clients.fds) ::send(fd, "{\"cmd\":\"status\"}\n", 17, MSG_NOSIGNAL);
  const Received r = receive(clients.fds, false, 20s);
  std::size_t answered = 0, out_of_fds = 0;
  for (const auto& line : r.lines) {
    const json j = json::parse(line, nullptr, false);
    answered += j.is_object() ? 1 : 0;
    out_of_fds += contains(line, "out of file descriptors") ? 1 : 0;
  }
  CHECK(answered == 10);
  CHECK(out_of_fds >= 1);  // the limit was really hit
  clients.close_all();
  REQUIRE(::prlimit(daemon.pid(), RLIMIT_NOFILE, &original, nullptr) == 0);
  const json after = control_status(files.socket);
  INFO("control before: ", before.dump(), "\ncontrol after: ", after.dump());
  REQUIRE(after.is_object());
  CHECK(after["refused_no_fds"].get<std::uint64_t>() >= out_of_fds);
  // A few wake-ups per client; the busy loop this replaces made millions in the same window.
  REQUIRE(before.is_object());
  CHECK(after["poll_wakeups"].get<std::uint64_t>() - before["poll_wakeups"].get<std::uint64_t>() < 300);
  daemon.signal(SIGTERM);
  CHECK(daemon.wait_for(20s).value_or(-1) == 0);
}

TEST_CASE(
    "a flood of 500 connections costs a bounded number of log lines and ends in a suppression summary") {
  DaemonFiles files("", kLongIdle);
  ChildProcess daemon({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_running(files));
  const std::size_t lines_at_start = count_log_lines(read_file(files.log), "control");
  for (int i = 0; i < 200; ++i) ::close(connect_unix(files.socket));  // connect and go
  Sockets held;
  open_idle(held, files.socket, 300);  // 8 regular, 4 on probation, 288 evicted
  const json control = control_status(files.socket);
  CHECK(control.value("evicted", 0) >= 288);
  CHECK(run_ctl(files, "shutdown") == 0);
  CHECK(daemon.wait_for(20s).value_or(-1) == 0);
  const std::string log = read_file(files.log);
  INFO("daemon log:\n", log);
  const std::size_t lines = count_log_lines(log, "control") - lines_at_start;
  CHECK(lines < 40);  // 5 per reason and window, plus one summary each
  CHECK(count_log_lines(log, "control: suppressed") >= 1);
  CHECK(contains(log, "similar messages (probation connections closed for newer ones"));
}
