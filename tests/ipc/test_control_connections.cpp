// The control server's connection handling in-process (the same thread layout as the daemon, so that the TSan
// build covers it): idle connections are closed and counted, probation only serves shutdown/pause/status, a
// newer probation connection displaces the older one, and counters() is read while the server thread runs.
#include <doctest/doctest.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "bikesim/ipc/control_client.hpp"
#include "bikesim/ipc/control_server.hpp"
#include "json_shape.hpp"
#include "ring_test_support.hpp"
#include "unix_socket.hpp"

using namespace bikesim;
using namespace bikesim::ipc;
using bikesim::test::request_line;
using nlohmann::json;

namespace {

int raw_connect(const std::string& path) {
  const int fd = bikesim::test::connect_unix(path);
  REQUIRE(fd >= 0);
  return fd;
}

// Everything the server sends until it closes the socket (hang guard: 10 s of silence).
std::string read_to_eof(int fd) {
  std::string all;
  char buf[1024];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 10000) <= 0) return all + "<no EOF>";
    const ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
    if (n <= 0) return all;
    all.append(buf, static_cast<std::size_t>(n));
  }
}

struct Server {
  std::string path = ipc::test::unique_socket_path("ctlconn");
  CommandQueue queue;
  ControlServer server;
  explicit Server(ControlServerOptions o)
      : server((o.socket_path = path, o), queue,
               [] {
                 return json{{"state", "RUNNING"}};
               },
               [] {}) {
    spdlog::set_level(spdlog::level::err);
    REQUIRE(server.start().ok());
  }
  ~Server() { server.stop(); }
};

}  // namespace

TEST_CASE("connections: idle ones are told and closed, and counted") {
  ControlServerOptions o;
  o.idle_timeout_s = 0.2;
  Server s(o);
  std::vector<int> fds;
  for (int i = 0; i < 3; ++i) fds.push_back(raw_connect(s.path));
  for (int fd : fds) {
    CHECK(read_to_eof(fd).find("no complete request line within 0.2 s") != std::string::npos);
    ::close(fd);
  }
  CHECK(s.server.counters().idle_closed == 3);
  CHECK(s.server.counters().poll_wakeups < 100);
}

TEST_CASE("status: the control object names each counter, the connections now and the limits") {
  const ControlServerOptions o;
  Server s(o);
  const int fd = raw_connect(s.path);
  const json control = json::parse(request_line(fd, R"({"cmd":"status"})"))["control"];
  ::close(fd);
  const std::string uid = std::to_string(::getuid());
  CHECK(bikesim::test::json_shape(control) == bikesim::test::JsonShape{{"poll_wakeups", "unsigned"},
                                                                       {"refused_no_fds", "unsigned"},
                                                                       {"accept_stalls", "unsigned"},
                                                                       {"idle_closed", "unsigned"},
                                                                       {"probation_admitted", "unsigned"},
                                                                       {"evicted", "unsigned"},
                                                                       {"probation_rejected", "unsigned"},
                                                                       {"regular", "unsigned"},
                                                                       {"probation", "unsigned"},
                                                                       {"regular_per_uid." + uid, "unsigned"},
                                                                       {"max_clients", "unsigned"},
                                                                       {"max_clients_per_uid", "unsigned"},
                                                                       {"probation_slots", "unsigned"},
                                                                       {"idle_timeout_s", "double"}});
  CHECK(control["poll_wakeups"].get<std::uint64_t>() > 0);
  CHECK(control["idle_closed"] == 0);
  CHECK(control["regular"] == 1);
  CHECK(control["regular_per_uid"][uid] == 1);
  CHECK(control["max_clients"] == o.max_clients);  // the defaults: 16, 8, 4 (each its own value)
  CHECK(control["max_clients_per_uid"] == o.max_clients_per_uid);
  CHECK(control["probation_slots"] == o.probation_slots);
  CHECK(control["idle_timeout_s"] == o.idle_timeout_s);
}

TEST_CASE("connections: probation serves shutdown/pause/status only, and a newer one displaces it") {
  ControlServerOptions o;
  o.max_clients = 1;
  o.max_clients_per_uid = 1;
  o.probation_slots = 1;
  o.idle_timeout_s = 600;
  Server s(o);
  const int regular = raw_connect(s.path);
  CHECK(json::parse(request_line(regular, R"({"cmd":"resume"})"))["ok"] == true);
  const int probation = raw_connect(s.path);
  const json refused = json::parse(request_line(probation, R"({"cmd":"resume"})"));
  CHECK(refused["ok"] == false);
  CHECK(refused["error"].get<std::string>().find("may only send shutdown, pause or status") !=
        std::string::npos);
  CHECK(json::parse(request_line(probation, R"({"cmd":"pause"})"))["ok"] == true);
  const json status = json::parse(request_line(probation, R"({"cmd":"status"})"));
  CHECK(status["control"]["regular"] == 1);
  CHECK(status["control"]["probation"] == 1);
  const int newer = raw_connect(s.path);
  CHECK(read_to_eof(probation).find("a newer connection took this spare slot") != std::string::npos);
  CHECK(json::parse(request_line(newer, R"({"cmd":"shutdown"})"))["ok"] == true);
  const ControlCounters c = s.server.counters();
  CHECK(c.probation_admitted == 2);
  CHECK(c.probation_rejected == 1);
  CHECK(c.evicted == 1);
  ControlCommand cmd;
  int queued = 0;
  while (s.queue.try_pop(cmd)) ++queued;
  CHECK(queued == 3);  // resume (regular), pause, shutdown; not the refused resume
  for (int fd : {regular, probation, newer}) ::close(fd);
}
