// Stress (>= 10 s): one writer at full speed, 4 reader processes, plus a reader killed with SIGKILL mid-read
// and a reader stopped with SIGSTOP for 2 s. Every accepted sample must pass its checksum and sit at its
// index; every reader accounts for its whole range exactly (accepted + lost == samples from its start to the
// final head).
#include <doctest/doctest.h>
#include <signal.h>

#include <cstdio>
#include <map>
#include <sstream>

#include "bikesim/ipc/state_ring_writer.hpp"
#include "ring_test_support.hpp"

using namespace bikesim;
using namespace bikesim::ipc;
using namespace std::chrono_literals;

namespace {
std::map<std::string, std::uint64_t> parse_result(const std::string& output) {
  std::map<std::string, std::uint64_t> m;
  const auto pos = output.find("result ");
  if (pos == std::string::npos) return m;
  std::istringstream in(output.substr(pos + 7));
  std::string kv;
  while (in >> kv) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) break;
    m[kv.substr(0, eq)] = std::stoull(kv.substr(eq + 1));
  }
  return m;
}
}  // namespace

TEST_CASE("stress: full-speed writer, 4 reader processes, SIGSTOP and SIGKILL readers, 10 s") {
  const std::string path = ipc::test::unique_shm_path("stress");
  RingWriterOptions opt;
  opt.slot_count = 1024;  // small on purpose: readers get lapped often
  opt.period_ns = 0;
  auto w = StateRingWriter::create(path, opt);
  REQUIRE(w.ok());
  StateRingWriter& writer = w.value();

  std::vector<std::unique_ptr<ipc::test::Child>> readers;
  for (int i = 0; i < 4; ++i) {
    readers.push_back(
        ipc::test::spawn({RING_TEST_PEER, "read", path, i % 2 == 0 ? "--from-oldest" : "--newest"}));
  }
  auto victim = ipc::test::spawn({RING_TEST_PEER, "read", path});
  for (auto& r : readers) REQUIRE_MESSAGE(r->wait_for_output("ready", 5s), r->output());
  REQUIRE(victim->wait_for_output("ready", 5s));

  const auto t0 = std::chrono::steady_clock::now();
  bool stopped = false, resumed = false, killed = false;
  std::uint64_t k = 0;
  for (;;) {
    writer.publish(ipc::test::make_checked_record(k++));
    if ((k & 4095) != 0) continue;
    writer.heartbeat_now();
    const auto t = std::chrono::steady_clock::now() - t0;
    if (!killed && t > 3s) {
      kill(victim->pid(), SIGKILL);  // almost certainly mid-read: it spins on read_next
      killed = true;
    }
    if (!stopped && t > 2s) {
      kill(readers[1]->pid(), SIGSTOP);
      stopped = true;
    }
    if (stopped && !resumed && t > 4s) {
      kill(readers[1]->pid(), SIGCONT);
      resumed = true;
    }
    if (t > 10s) break;
  }
  const std::uint64_t written = writer.published();
  CHECK(victim->wait(5s) == 128 + SIGKILL);
  { StateRingWriter gone = std::move(writer); }  // the writer exits: file removed, readers drain and report
  MESSAGE("written: " << written << " samples in ~10 s");
  // (Debug build, 2 shared cores, 5 busy processes: throughput figures belong to bench/ipc.)
  CHECK(written > 100'000);  // the writer kept going (no rate asserted: shared, noisy machine)

  for (std::size_t i = 0; i < readers.size(); ++i) {
    const int code = readers[i]->wait(20s);
    INFO("reader " << i << ": " << readers[i]->output());
    REQUIRE(code == 0);
    auto m = parse_result(readers[i]->output());
    REQUIRE(m.count("accepted"));
    MESSAGE("reader " << i << ": accepted " << m["accepted"] << ", lost " << m["lost"] << " (torn "
                      << m["torn"] << "), range " << m["start"] << ".." << m["end"]);
    CHECK(m["bad"] == 0);        // every accepted sample passed its checksum
    CHECK(m["misplaced"] == 0);  // and carried the cycle number of its index
    CHECK(m["accepted"] > 0);
    CHECK(m["end"] == written);  // drained to the final head
    CHECK(m["accepted"] + m["lost"] == m["end"] - m["start"]);
    if (i == 1) CHECK(m["lost"] > 0);  // stopped for 2 s while the writer ran: lapped
  }
  unlink(path.c_str());
}
