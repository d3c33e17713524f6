// Who owns the state ring (docs/design.md §13), with the real daemon, real files and real signals:
// - item 5: bikesimd never removes a file at its ring path that is not its own ring (exit 78, the file
// intact);
// - item 6: a fake ring put at the path by another user is refused by `bikesimctl status` and by the daemon;
// - item 14: right after `kill -9` of the daemon, `bikesimctl status` says "not running" (its pid is gone),
// and a
//   missing group is named in one warning.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "bikesim/core/run_state.hpp"
#include "bikesim/ipc/ring_layout.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"
#include "daemon_fixture.hpp"
#include "skip.hpp"

using namespace bikesim;
using namespace bikesim::test;
using namespace std::chrono_literals;

namespace {

std::size_t count_of(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (auto at = s.find(part); at != std::string::npos; at = s.find(part, at + 1)) ++n;
  return n;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void put_word(std::string& bytes, std::size_t offset, std::uint64_t v) {
  std::memcpy(bytes.data() + offset, &v, 8);
}

std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::uint64_t(ts.tv_sec) * 1'000'000'000ull + std::uint64_t(ts.tv_nsec);
}

// The bytes of a real ring whose last sample says RUNNING, claimed by `writer_pid` (start time unknown) with
// a heartbeat of now: what a squatter would fake.
std::string plausible_ring(std::uint64_t writer_pid) {
  const std::string tmp = "/dev/shm/" + unique_name("bikesim-test-template");
  {
    ipc::RingWriterOptions o;
    o.slot_count = 1024;
    o.unlink_on_close = false;
    o.group.clear();
    auto w = ipc::StateRingWriter::create(tmp, o);
    REQUIRE(w.ok());
    core::CycleRecord r{};
    r.cycle = 12345;
    r.state = static_cast<std::uint64_t>(core::RunState::kRunning);
    w->publish(r);
  }
  std::string bytes = read_bytes(tmp);
  std::filesystem::remove(tmp);
  put_word(bytes, offsetof(ipc::RingHeader, writer_pid), writer_pid);
  put_word(bytes, offsetof(ipc::RingHeader, writer_start_ticks), 0);
  put_word(bytes, offsetof(ipc::RingHeader, writer_closed), 0);
  put_word(bytes, offsetof(ipc::RingHeader, heartbeat_ns), monotonic_ns());
  return bytes;
}

// The daemon's config with its ring at `ring` and `ipc_extra` added to [ipc].
void write_config(const DaemonFiles& files, const std::string& ring, const std::string& ipc_extra = "") {
  std::ofstream f(files.config, std::ios::trunc);
  f << "[loop]\nrequire_rt = false\n[ipc]\nring_path = \"" << ring << "\"\ncontrol_socket = \""
    << files.socket << "\"\n"
    << ipc_extra << "[dds]\nenabled = false\n";
}

struct Ctl {
  int code = -1;
  std::string output;
};

Ctl ctl_status(const DaemonFiles& files, const std::string& ring) {
  const std::string log = files.dir + "/status.log";
  ChildProcess c({bikesimctl_path(), "--ring", ring, "status"}, {}, log);
  const auto status = c.wait_for(30s);
  REQUIRE(status.has_value());
  return {*status, read_file(log)};
}

char process_state(pid_t pid) {
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  return close == std::string::npos || close + 2 >= stat.size() ? '?' : stat[close + 2];
}

}  // namespace

TEST_CASE(
    "bikesimd refuses (exit 78) a ring path holding a file that is not its own ring, and leaves it intact") {
  struct Case {
    const char* what;
    std::string bytes;
    uid_t owner;
    const char* found;  // in the error
  };
  const std::vector<Case> cases{
      {"an empty file", "", geteuid(), "is 0 bytes"},
      {"a file of zeros", std::string(16384, '\0'), geteuid(), "first bytes are zero"},
      {"a foreign header", "NOTARING" + std::string(8184, 'x'), geteuid(), "not a bikesim state ring"},
      {"a valid ring of another uid, writer gone", plausible_ring(999999), 65534, "owned by uid 65534"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.what);
    if (c.owner != geteuid() && geteuid() != 0) {
      MESSAGE("not run: ", c.what, " (chown needs root)");
      continue;
    }
    DaemonFiles files;
    write_bytes(files.ring, c.bytes);
    REQUIRE(chown(files.ring.c_str(), c.owner, c.owner) == 0);
    ChildProcess d({bikesimd_path(), "--config", files.config}, {}, files.log);
    const auto status = d.wait_for(30s);
    REQUIRE_MESSAGE(status.has_value(), read_file(files.log));
    CHECK(*status == 78);
    const std::string log = read_file(files.log);
    CHECK_MESSAGE(contains(log, files.ring), log);
    CHECK_MESSAGE(contains(log, c.found), log);
    CHECK(contains(log, "ipc.ring_path"));
    CHECK_FALSE(contains(log, "replacing the file"));
    CHECK(read_bytes(files.ring) == c.bytes);
    struct stat st {};
    REQUIRE(lstat(files.ring.c_str(), &st) == 0);
    CHECK(st.st_uid == c.owner);
  }
}

TEST_CASE(
    "after kill -9 of the daemon, bikesimctl status says not running at once (the writer pid is gone)") {
  DaemonFiles files;
  ChildProcess d({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_text(files.log, "ready: loop running", 30s));
  REQUIRE(ctl_status(files, files.ring).code == 0);
  const pid_t pid = d.pid();
  d.signal(SIGKILL);
  // Not yet reaped: a zombie still answers kill(pid, 0). Wait until the kernel says so (no timing assumed).
  for (int i = 0; i < 1000 && process_state(pid) != 'Z'; ++i) std::this_thread::sleep_for(10ms);
  REQUIRE(process_state(pid) == 'Z');
  const Ctl zombie = ctl_status(files, files.ring);
  CHECK(zombie.code == 3);
  CHECK_MESSAGE(contains(zombie.output, "writer pid " + std::to_string(pid) + " is gone"), zombie.output);
  REQUIRE(d.wait_for(10s).has_value());  // reaped
  const Ctl gone = ctl_status(files, files.ring);
  CHECK(gone.code == 3);
  CHECK_MESSAGE(contains(gone.output, "bikesimd is not running"), gone.output);
  CHECK(contains(gone.output, "writer pid " + std::to_string(pid) + " is gone"));
  CHECK_FALSE(contains(gone.output, "RUNNING"));
}

TEST_CASE("a configured group that does not exist is named in one warning, with the ring and the socket") {
  DaemonFiles files;
  const std::string group = "bikesim-nosuch-" + std::to_string(getpid());
  write_config(files, files.ring, "group = \"" + group + "\"\n");
  ChildProcess d({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_text(files.log, "ready: loop running", 30s));
  d.signal(SIGTERM);
  REQUIRE(d.wait_for(10s).has_value());
  const std::string log = read_file(files.log);
  CHECK_MESSAGE(count_of(log, "group " + group + " does not exist") == 1, log);
  const auto line_at = log.find("group " + group + " does not exist");
  REQUIRE(line_at != std::string::npos);
  const std::string line = log.substr(line_at, log.find('\n', line_at) - line_at);
  CHECK(contains(line, files.ring));
  CHECK(contains(line, files.socket));
}

TEST_CASE(
    "a fake ring put at the path by another user: bikesimctl status refuses it, the daemon too (exit 78)") {
  if (geteuid() != 0) return bikesim::test::skip_test("chown to another user needs root");
  DaemonFiles files;
  const std::string fake = plausible_ring(1);  // pid 1 is alive; heartbeat fresh
  write_bytes(files.ring, fake);
  REQUIRE(chown(files.ring.c_str(), 65534, 65534) == 0);

  const Ctl status = ctl_status(files, files.ring);
  CHECK(status.code != 0);
  CHECK(status.code != 3);  // not "not running": someone else's file
  CHECK_MESSAGE(contains(status.output, "owned by uid 65534"), status.output);
  CHECK_FALSE(contains(status.output, "RUNNING"));

  ChildProcess d({bikesimd_path(), "--config", files.config}, {}, files.log);
  const auto code = d.wait_for(30s);
  REQUIRE(code.has_value());
  CHECK(*code == 78);
  const std::string log = read_file(files.log);
  CHECK_MESSAGE(contains(log, "owned by uid 65534"), log);
  CHECK(contains(log, "world-writable"));  // /dev/shm: warned before
  CHECK(read_bytes(files.ring) == fake);
}

TEST_CASE("a ring in a directory only the daemon's user can write: no world-writable warning") {
  DaemonFiles files;
  const std::string dir = files.dir + "/run";
  std::filesystem::create_directories(dir);
  REQUIRE(chmod(dir.c_str(), 0750) == 0);
  write_config(files, dir + "/state");
  ChildProcess d({bikesimd_path(), "--config", files.config}, {}, files.log);
  REQUIRE(wait_for_text(files.log, "ready: loop running", 30s));
  CHECK(ctl_status(files, dir + "/state").code == 0);
  d.signal(SIGTERM);
  REQUIRE(d.wait_for(10s).has_value());
  CHECK_FALSE(contains(read_file(files.log), "world-writable"));
}
