// bikesimctl against real processes: ring_test_peer's fake daemon (1 kHz ring writer + control server) stands
// in for bikesimd (the daemon end-to-end tests live with the daemon).
#include <doctest/doctest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "contains.hpp"
#include "ring_test_support.hpp"

using namespace bikesim::ipc;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

struct Run {
  int code = -1;
  std::string output;
};

Run ctl(const std::vector<std::string>& args, std::chrono::milliseconds timeout = 10s) {
  std::vector<std::string> argv{BIKESIMCTL};
  argv.insert(argv.end(), args.begin(), args.end());
  auto child = test::spawn(argv);
  REQUIRE(child);
  const int code = child->wait(timeout);
  return {code, child->output()};
}

using bikesim::test::contains;

struct FakeDaemon {
  std::string ring = test::unique_shm_path("ctl-ring");
  std::string socket = test::unique_socket_path("ctl");
  std::unique_ptr<test::Child> child;
  void start(double seconds = 30) {
    child = test::spawn({RING_TEST_PEER, "fake-daemon", ring, socket, std::to_string(seconds)});
    REQUIRE(child);
    REQUIRE_MESSAGE(child->wait_for_output("ready", 5s), child->output());
  }
  std::vector<std::string> paths() const { return {"--ring", ring, "--socket", socket}; }
  ~FakeDaemon() {
    child.reset();  // SIGKILL if still running
    unlink(ring.c_str());
    unlink(socket.c_str());
  }
};

std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    FAIL("no column " << name);
    return 0;
  }
};

Csv read_csv(const std::string& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

}  // namespace

TEST_CASE("bikesimctl --help explains itself") {
  const Run r = ctl({"--help"});
  CHECK(r.code == 0);
  CHECK(contains(r.output, "watch and control a running bikesimd"));
  CHECK(contains(r.output, "record"));
  CHECK(contains(r.output, "set-speed"));
  CHECK(contains(r.output, "Exit codes"));
}

TEST_CASE("bikesimctl: clear message when the daemon is not running") {
  const std::string ring = test::unique_shm_path("none");
  const std::string sock = test::unique_socket_path("none");
  const Run status = ctl({"--ring", ring, "status"});
  CHECK(status.code == 3);
  CHECK(contains(status.output, "bikesimd is not running"));
  CHECK(contains(status.output, ring));
  const Run speed = ctl({"--socket", sock, "set-speed", "3"});
  CHECK(speed.code == 3);
  CHECK(contains(speed.output, "bikesimd is not running"));
  const Run rec = ctl({"--ring", ring, "record", "/dev/null"});
  CHECK(rec.code == 3);
  // The environment variables select the paths too.
  auto child = test::spawn({BIKESIMCTL, "status"}, {"BIKESIM_RING=" + ring});
  CHECK(child->wait() == 3);
  CHECK(contains(child->output(), ring));
}

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("bikesimctl record never overwrites an existing file (exit 2) unless --force") {
  const std::string ring = test::unique_shm_path("none");
  const std::string keep = test::unique_shm_path("keep") + ".csv";
  { std::ofstream(keep) << "t_s,cycle\n0,0\n"; }
  const Run refused = ctl({"--ring", ring, "record", keep});
  CHECK(refused.code == 2);
  CHECK(contains(refused.output, keep + " exists"));
  CHECK(contains(refused.output, "--force"));
  CHECK(slurp(keep) == "t_s,cycle\n0,0\n");
  // --force gets past the check (here to "not running", which leaves the file alone too).
  const Run forced = ctl({"--ring", ring, "record", keep, "--force"});
  CHECK(forced.code == 3);
  CHECK(slurp(keep) == "t_s,cycle\n0,0\n");
  std::remove(keep.c_str());
}

TEST_CASE("bikesimctl against a running (fake) daemon: status, stats, watch, record, commands with acks") {
  FakeDaemon d;
  d.start();
  std::this_thread::sleep_for(100ms);

  SUBCASE("status") {
    const Run text = ctl(cat(d.paths(), {"status"}));
    CHECK(text.code == 0);
    CHECK(contains(text.output, "state        RUNNING"));
    CHECK(contains(text.output, "speed        5.00 m/s"));
    CHECK(contains(text.output, "wake-up      p50"));
    const Run js = ctl(cat(d.paths(), {"status", "--json"}));
    REQUIRE(js.code == 0);
    const json j = json::parse(js.output);
    CHECK(j["state"] == "RUNNING");
    CHECK(j["loop"]["cycles"].get<std::uint64_t>() > 10);
    CHECK(j["ring"]["writer_pid"] == d.child->pid());
  }
  SUBCASE("stats") {
    const Run r = ctl(cat(d.paths(), {"stats"}));
    CHECK(r.code == 0);
    CHECK(contains(r.output, "wake-up latency"));
    const Run js = ctl(cat(d.paths(), {"stats", "--json"}));
    REQUIRE(js.code == 0);
    CHECK(json::parse(js.output)["samples"].get<std::uint64_t>() > 0);
  }
  SUBCASE("watch --count") {
    const Run r = ctl(cat(d.paths(), {"watch", "--count", "3", "--rate-hz", "20"}));
    CHECK(r.code == 0);
    std::size_t screens = 0;
    for (auto p = r.output.find("\x1b[H\x1b[2J"); p != std::string::npos;
         p = r.output.find("\x1b[H\x1b[2J", p + 1)) {
      ++screens;
    }
    CHECK(screens == 3);
  }
  SUBCASE("record --duration 1: 1000 consecutive cycles, nothing lost") {
    const std::string csv_path = test::unique_shm_path("rec") + ".csv";
    const Run r = ctl(cat(d.paths(), {"record", csv_path, "--duration", "1"}));
    CHECK_MESSAGE(r.code == 0, r.output);
    CHECK(contains(r.output, "wrote 1000 samples"));
    CHECK(contains(r.output, "lost 0 to laps"));
    const Csv csv = read_csv(csv_path);
    REQUIRE(csv.rows.size() == 1000);
    const std::size_t cycle = csv.column("cycle");
    for (std::size_t i = 1; i < csv.rows.size(); ++i) {
      REQUIRE(std::stoull(csv.rows[i][cycle]) == std::stoull(csv.rows[i - 1][cycle]) + 1);
    }
    unlink(csv_path.c_str());
  }
  SUBCASE("set-speed is applied and acknowledged; out of range is rejected") {
    const Run ok = ctl(cat(d.paths(), {"set-speed", "3.5"}));
    CHECK_MESSAGE(ok.code == 0, ok.output);
    CHECK(contains(ok.output, "applied by the loop"));
    const json j = json::parse(ctl(cat(d.paths(), {"status", "--json"})).output);
    CHECK(j["speed_mps"] == 3.5);
    const Run bad = ctl(cat(d.paths(), {"set-speed", "50"}));
    CHECK(bad.code == 4);
    CHECK(contains(bad.output, "out of range [0, 10]"));
  }
  SUBCASE("pause / resume change the state") {
    CHECK(ctl(cat(d.paths(), {"pause"})).code == 0);
    CHECK(json::parse(ctl(cat(d.paths(), {"status", "--json"})).output)["state"] == "PAUSED");
    CHECK(ctl(cat(d.paths(), {"resume"})).code == 0);
    CHECK(json::parse(ctl(cat(d.paths(), {"status", "--json"})).output)["state"] == "RUNNING");
  }
  SUBCASE("perturb shows in a concurrent recording as T_phi for the requested duration") {
    const std::string csv_path = test::unique_shm_path("perturb") + ".csv";
    auto rec = test::spawn(cat({BIKESIMCTL}, cat(d.paths(), {"record", csv_path, "--duration", "1"})));
    REQUIRE_MESSAGE(rec->wait_for_output("recording", 5s), rec->output());  // attached
    std::this_thread::sleep_for(100ms);
    const Run p = ctl(cat(d.paths(), {"perturb", "--roll", "--amplitude-nm", "20", "--duration-s", "0.05"}));
    CHECK_MESSAGE(p.code == 0, p.output);
    CHECK(rec->wait() == 0);
    const Csv csv = read_csv(csv_path);
    const std::size_t t_phi = csv.column("T_phi_Nm");
    std::size_t pushed = 0;
    for (const auto& row : csv.rows) pushed += std::stod(row[t_phi]) == 20.0;
    CHECK(pushed >= 49);
    CHECK(pushed <= 51);
    unlink(csv_path.c_str());
  }
  SUBCASE("usage errors") {
    CHECK(ctl(cat(d.paths(), {"reset", "--x0-deg", "1,2,3"})).code == 2);
    CHECK(ctl(cat(d.paths(), {"perturb", "--amplitude-nm", "1", "--duration-s", "0.1"})).code == 2);
    CHECK(ctl(cat(d.paths(), {"frobnicate"})).code == 2);
    const Run reset = ctl(cat(d.paths(), {"reset", "--x0-deg", "5,0,0,0"}));
    CHECK_MESSAGE(reset.code == 0, reset.output);
  }
  SUBCASE("shutdown stops the daemon") {
    const Run r = ctl(cat(d.paths(), {"shutdown"}));
    CHECK(r.code == 0);
    CHECK(d.child->wait(5s) == 0);
    CHECK(contains(d.child->output(), "done"));
    CHECK(ctl(cat(d.paths(), {"status"})).code == 3);
  }
}

TEST_CASE("bikesimctl record: the daemon restarting under it stops the recording with exit code 6") {
  FakeDaemon d;
  d.start();
  const std::string csv_path = test::unique_shm_path("restart") + ".csv";
  auto rec = test::spawn(cat({BIKESIMCTL}, cat(d.paths(), {"record", csv_path})));
  REQUIRE_MESSAGE(rec->wait_for_output("recording", 5s), rec->output());  // attached
  std::this_thread::sleep_for(300ms);
  // The recorder checks the writer every 100 ms; a restart it sees as one step (not first "writer gone") is
  // one that happens while it is not looking. Stopping it makes that deterministic: on a loaded machine the
  // new daemon's start took longer than 100 ms and the recorder rightly reported "the daemon stopped"
  // instead.
  kill(rec->pid(), SIGSTOP);
  kill(d.child->pid(), SIGKILL);  // crash: ring file stays behind
  d.child->wait();
  d.start();  // a new daemon replaces the file (new generation)
  kill(rec->pid(), SIGCONT);
  const int code = rec->wait(10s);
  CHECK_MESSAGE(code == 6, rec->output());
  CHECK(contains(rec->output(), "restarted"));
  CHECK(contains(rec->output(), "lost 0 to laps"));
  CHECK(read_csv(csv_path).rows.size() > 100);
  unlink(csv_path.c_str());
}

TEST_CASE("bikesimctl record: a daemon that dies ends the recording after draining the ring") {
  FakeDaemon d;
  d.start();
  const std::string csv_path = test::unique_shm_path("died") + ".csv";
  auto rec =
      test::spawn(cat({BIKESIMCTL}, cat(d.paths(), {"--max-heartbeat-age-s", "0.3", "record", csv_path})));
  REQUIRE_MESSAGE(rec->wait_for_output("recording", 5s), rec->output());  // attached
  std::this_thread::sleep_for(300ms);
  kill(d.child->pid(), SIGKILL);
  const int code = rec->wait(10s);
  CHECK_MESSAGE(code == 0, rec->output());
  // Its pid is gone at once: the heartbeat need not age first (docs/design.md §13).
  CHECK_MESSAGE(contains(rec->output(), "daemon stopped (writer process gone)"), rec->output());
  unlink(csv_path.c_str());
}
