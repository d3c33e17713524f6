// State ring: writer/reader agreement, laps, torn reads, attach errors on corrupted files, ownership of the
// file (live writer refuses a second one, a dead writer's file is replaced), restarts seen by readers. Real
// /dev/shm files.
#include <doctest/doctest.h>
#include <grp.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <thread>
#include <type_traits>

#include "bikesim/ipc/state_ring_reader.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"
#include "ring_test_support.hpp"

using namespace bikesim;
using namespace bikesim::ipc;
using namespace std::chrono_literals;

// The reader and the writer own a mapping: moving hands it over (never throwing, so that Result<> and the
// daemon's members may hold them), copying would map or unmap it twice and does not compile.
static_assert(std::is_nothrow_move_constructible_v<StateRingReader>);
static_assert(std::is_nothrow_move_assignable_v<StateRingReader>);
static_assert(!std::is_copy_constructible_v<StateRingReader> && !std::is_copy_assignable_v<StateRingReader>);
static_assert(std::is_nothrow_move_constructible_v<StateRingWriter>);
static_assert(std::is_nothrow_move_assignable_v<StateRingWriter>);
static_assert(!std::is_copy_constructible_v<StateRingWriter> && !std::is_copy_assignable_v<StateRingWriter>);

namespace {

// Removes the file at the end of a test whatever happens.
struct ShmPath {
  std::string path;
  explicit ShmPath(const std::string& tag) : path(ipc::test::unique_shm_path(tag)) {}
  ~ShmPath() { unlink(path.c_str()); }
  operator const std::string&() const { return path; }  // NOLINT
};

RingWriterOptions small(std::size_t slots = 64) {
  RingWriterOptions o;
  o.slot_count = slots;
  return o;
}

RingReaderOptions oldest() {
  RingReaderOptions o;
  o.from_oldest = true;
  return o;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void put_word(std::string& bytes, std::size_t offset, std::uint64_t v) {
  std::memcpy(bytes.data() + offset, &v, 8);
}

bool same_words(const core::CycleRecord& a, const core::CycleRecord& b) {
  return std::memcmp(&a, &b, sizeof(a)) == 0;
}

}  // namespace

TEST_CASE("writer and reader agree on every sample") {
  ShmPath path("agree");
  auto w = StateRingWriter::create(path, small());
  REQUIRE_MESSAGE(w.ok(), (w.ok() ? "" : w.error().message));
  auto r = StateRingReader::attach(path);
  REQUIRE_MESSAGE(r.ok(), (r.ok() ? "" : r.error().message));
  core::CycleRecord out;
  CHECK(r->read_next(out).status == ReadStatus::kEmpty);
  for (std::uint64_t k = 0; k < 50; ++k) w->publish(ipc::test::make_checked_record(k));
  for (std::uint64_t k = 0; k < 50; ++k) {
    const ReadResult res = r->read_next(out);
    REQUIRE(res.status == ReadStatus::kOk);
    CHECK(same_words(out, ipc::test::make_checked_record(k)));
  }
  CHECK(r->read_next(out).status == ReadStatus::kEmpty);
  CHECK(r->accepted() == 50);
  CHECK(r->lost() == 0);
  CHECK(r->generation() == w->generation());
  CHECK(r->writer_pid() == static_cast<std::uint64_t>(getpid()));
  CHECK(r->check() == WriterLiveness::kAlive);
  // latest() is the newest sample and does not move the cursor.
  w->publish(ipc::test::make_checked_record(50));
  REQUIRE(r->latest(out));
  CHECK(out.cycle == 50);
  CHECK(r->cursor() == 50);
}

TEST_CASE("file is created 0640, regular, sized for the declared slots") {
  ShmPath path("mode");
  auto w = StateRingWriter::create(path, small(128));
  REQUIRE(w.ok());
  struct stat st {};
  REQUIRE(lstat(path.path.c_str(), &st) == 0);
  CHECK(S_ISREG(st.st_mode));
  CHECK((st.st_mode & 07777) == 0640);
  CHECK(static_cast<std::size_t>(st.st_size) == ring_file_size(128));
}

TEST_CASE("the file is given to the configured group when that group exists") {
  // The machine may have no group bikesim; any existing group shows the mechanism (chown needs root or
  // membership).
  group* g = getgrnam("users");
  if (g == nullptr) return;
  ShmPath path("group");
  RingWriterOptions o = small();
  o.group = "users";
  auto w = StateRingWriter::create(path, o);
  REQUIRE(w.ok());
  struct stat st {};
  REQUIRE(lstat(path.path.c_str(), &st) == 0);
  if (getuid() == 0) CHECK(st.st_gid == g->gr_gid);
  o.group = "no-such-group-bikesim-test";  // a missing group is not an error
  ShmPath path2("nogroup");
  CHECK(StateRingWriter::create(path2, o).ok());
}

TEST_CASE(
    "a reader that starts late begins at the newest sample, from_oldest at the oldest still in the ring") {
  ShmPath path("late");
  auto w = StateRingWriter::create(path, small(16));
  REQUIRE(w.ok());
  for (std::uint64_t k = 0; k < 40; ++k) w->publish(ipc::test::make_checked_record(k));
  auto newest = StateRingReader::attach(path);
  REQUIRE(newest.ok());
  CHECK(newest->cursor() == 40);
  auto old = StateRingReader::attach(path, oldest());
  REQUIRE(old.ok());
  CHECK(old->cursor() == 40 - 16 + 1);
  core::CycleRecord out;
  REQUIRE(old->read_next(out).status == ReadStatus::kOk);
  CHECK(out.cycle == 25);
}

TEST_CASE("laps are counted exactly: lost = samples overwritten before they were read") {
  ShmPath path("laps");
  constexpr std::size_t kSlots = 64;
  auto w = StateRingWriter::create(path, small(kSlots));
  REQUIRE(w.ok());
  auto r = StateRingReader::attach(path);
  REQUIRE(r.ok());
  constexpr std::uint64_t kWritten = 3 * kSlots + 5;
  for (std::uint64_t k = 0; k < kWritten; ++k) w->publish(ipc::test::make_checked_record(k));
  core::CycleRecord out;
  std::uint64_t lost = 0, accepted = 0, first_cycle = ~0ull;
  for (;;) {
    const ReadResult res = r->read_next(out);
    if (res.status == ReadStatus::kEmpty) break;
    lost += res.lost;
    if (res.status == ReadStatus::kOk) {
      if (first_cycle == ~0ull) first_cycle = out.cycle;
      CHECK(ipc::test::record_is_intact(out));
      ++accepted;
    }
  }
  // Samples [kWritten - kSlots, kWritten) were still in the ring: exactly those are read, the rest is lost.
  CHECK(accepted == kSlots);
  CHECK(lost == kWritten - kSlots);
  CHECK(r->lost() == lost);
  CHECK(first_cycle == kWritten - kSlots);
  CHECK(accepted + lost == kWritten);
}

namespace {
struct TornContext {
  StateRingWriter* writer;
  std::uint64_t next;
  std::uint64_t count;
  int calls = 0;
};
}  // namespace

TEST_CASE("torn read: a reader interrupted mid-copy rejects the slot") {
  ShmPath path("torn");
  auto w = StateRingWriter::create(path, small(4));
  REQUIRE(w.ok());
  auto r = StateRingReader::attach(path);
  REQUIRE(r.ok());
  w->publish(ipc::test::make_checked_record(0));
  // While the reader copies sample 0 the writer wraps around and overwrites its slot with sample 4.
  TornContext ctx{&w.value(), 1, 4};
  r->set_copy_hook_for_test(
      [](void* p) {
        auto* c = static_cast<TornContext*>(p);
        if (c->calls++ > 0) return;
        for (std::uint64_t i = 0; i < c->count; ++i)
          c->writer->publish(ipc::test::make_checked_record(c->next++));
      },
      &ctx);
  core::CycleRecord out;
  out.cycle = 12345;
  const ReadResult res = r->read_next(out);
  CHECK(ctx.calls == 1);
  CHECK(res.status == ReadStatus::kTorn);
  CHECK(res.lost == 1);
  CHECK(out.cycle == 12345);  // nothing handed out
  CHECK(r->torn() == 1);
  CHECK(r->lost() == 1);
  // The reader continues with sample 1 and every later one intact.
  for (std::uint64_t k = 1; k <= 4; ++k) {
    REQUIRE(r->read_next(out).status == ReadStatus::kOk);
    CHECK(out.cycle == k);
    CHECK(ipc::test::record_is_intact(out));
  }
  CHECK(r->read_next(out).status == ReadStatus::kEmpty);
}

TEST_CASE("a copy hook that does not disturb the slot lets the sample through") {
  ShmPath path("untorn");
  auto w = StateRingWriter::create(path, small(4));
  REQUIRE(w.ok());
  auto r = StateRingReader::attach(path);
  REQUIRE(r.ok());
  w->publish(ipc::test::make_checked_record(0));
  int calls = 0;
  r->set_copy_hook_for_test([](void* p) { ++*static_cast<int*>(p); }, &calls);
  core::CycleRecord out;
  CHECK(r->read_next(out).status == ReadStatus::kOk);
  CHECK(calls == 1);
}

TEST_CASE("loop counters are mirrored into the header") {
  ShmPath path("counters");
  auto w = StateRingWriter::create(path, small());
  REQUIRE(w.ok());
  auto r = StateRingReader::attach(path);
  REQUIRE(r.ok());
  core::LoopCounters c;
  c.cycles = 1000;
  c.overruns = 3;
  c.max_latency_ns = 42'000;
  c.start_realtime_ns = 77;
  for (std::size_t b = 0; b < core::kLatencyHistogramBins; ++b) c.latency_histogram_us[b] = b * 3 + 1;
  w->update_counters(c);
  CHECK(r->counters().cycles == 1000);  // scalars at once
  CHECK(r->counters().overruns == 3);
  CHECK(r->counters().latency_histogram_us[0] == 1);
  CHECK(r->counters().latency_histogram_us[core::kLatencyHistogramBins - 1] == 0);  // not yet: chunked
  for (std::size_t i = 1; i < core::kLatencyHistogramBins / StateRingWriter::kHistogramChunkBins; ++i) {
    w->update_counters(c);
  }
  const auto got = r->counters();
  for (std::size_t b = 0; b < core::kLatencyHistogramBins; ++b)
    REQUIRE(got.latency_histogram_us[b] == b * 3 + 1);
  c.latency_histogram_us[1000] = 5;
  w->update_counters_full(c);
  CHECK(r->counters().latency_histogram_us[1000] == 5);
}

TEST_CASE(
    "attach: missing file, empty file, truncated, bad magic, wrong version, bad layout, schema mismatch") {
  ShmPath path("corrupt-src");
  auto w = StateRingWriter::create(path, small(64));
  REQUIRE(w.ok());
  for (std::uint64_t k = 0; k < 10; ++k) w->publish(ipc::test::make_checked_record(k));
  const std::string good = read_file(path);
  REQUIRE(good.size() == ring_file_size(64));
  ShmPath bad("corrupt");

  auto expect = [&](const std::string& bytes, ErrorCode code, const std::string& text) {
    write_file(bad, bytes);
    auto r = StateRingReader::attach(bad);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == code);
    CHECK_MESSAGE(r.error().message.find(text) != std::string::npos, r.error().message);
    CHECK(r.error().message.find(bad.path) != std::string::npos);  // names the file
  };
  // The good file with one header word overwritten.
  auto patched = [&](std::size_t offset, std::uint64_t value) {
    std::string b = good;
    put_word(b, offset, value);
    return b;
  };

  SUBCASE("missing") {
    auto r = StateRingReader::attach(bad);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::kMissing);
    CHECK(r.error().message.find("does not exist") != std::string::npos);
  }
  SUBCASE("empty") { expect("", ErrorCode::kNotReady, "0 bytes"); }
  SUBCASE("shorter than the header") { expect(good.substr(0, 100), ErrorCode::kTooSmall, "smaller than"); }
  SUBCASE("truncated slots") { expect(good.substr(0, good.size() / 2), ErrorCode::kTooSmall, "truncated"); }
  SUBCASE("bad magic") {
    expect(patched(0, fourcc8("NOTARING")), ErrorCode::kBadMagic, "not a bikesim state ring");
  }
  SUBCASE("magic not written yet") { expect(patched(0, 0), ErrorCode::kNotReady, "not initialized"); }
  SUBCASE("incompatible major version") {
    expect(patched(offsetof(RingHeader, version_major), 2), ErrorCode::kIncompatibleVersion, "version 2.0");
  }
  SUBCASE("newer minor version is accepted") {
    write_file(bad, patched(offsetof(RingHeader, version_minor), 7));
    RingReaderOptions o;
    o.max_heartbeat_age = 0ns;  // the copy's heartbeat is not renewed
    auto r = StateRingReader::attach(bad, o);
    REQUIRE(r.ok());
    CHECK(r->version_minor() == 7);
  }
  SUBCASE("slot count not a power of two") {
    expect(patched(offsetof(RingHeader, slot_count), 48), ErrorCode::kBadLayout, "slot_count 48");
  }
  SUBCASE("slot count larger than the file") {
    expect(patched(offsetof(RingHeader, slot_count), 128), ErrorCode::kTooSmall, "header declares");
  }
  SUBCASE("schema mismatch") {
    expect(patched(offsetof(RingHeader, schema_hash), kSchemaHash ^ 1), ErrorCode::kSchemaMismatch, "schema");
  }
}

TEST_CASE("attach: stale heartbeat is refused unless the age check is off") {
  ShmPath path("stale");
  auto w = StateRingWriter::create(path, small());
  REQUIRE(w.ok());
  std::this_thread::sleep_for(120ms);
  RingReaderOptions strict;
  strict.max_heartbeat_age = 50ms;
  auto r = StateRingReader::attach(path, strict);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::kStale);
  CHECK(r.error().message.find("pid " + std::to_string(getpid())) != std::string::npos);
  RingReaderOptions lax;
  lax.max_heartbeat_age = 0ns;
  CHECK(StateRingReader::attach(path, lax).ok());
  w->heartbeat_now();
  auto fresh = StateRingReader::attach(path, strict);
  REQUIRE(fresh.ok());
  CHECK(fresh->check() == WriterLiveness::kAlive);
  std::this_thread::sleep_for(120ms);
  CHECK(fresh->check() == WriterLiveness::kStale);
}

TEST_CASE("a second writer on a live ring refuses, naming the path and the pid") {
  ShmPath path("second");
  auto first = StateRingWriter::create(path, small());
  REQUIRE(first.ok());
  auto second = StateRingWriter::create(path, small());
  REQUIRE_FALSE(second.ok());
  CHECK(second.error().code == ErrorCode::kInUse);
  CHECK(second.error().message.find(path.path) != std::string::npos);
  CHECK(second.error().message.find("pid " + std::to_string(getpid())) != std::string::npos);
  // The first writer is untouched.
  auto r = StateRingReader::attach(path);
  REQUIRE(r.ok());
  CHECK(r->generation() == first->generation());
}

TEST_CASE("a writer in another live process blocks a second writer, after SIGKILL its file is replaced") {
  ShmPath path("holder");
  auto holder = ipc::test::spawn({RING_TEST_PEER, "hold", path.path});
  REQUIRE(holder);
  REQUIRE_MESSAGE(holder->wait_for_output("ready", 5s), holder->output());
  auto refused = StateRingWriter::create(path, small());
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().code == ErrorCode::kInUse);
  CHECK(refused.error().message.find("pid " + std::to_string(holder->pid())) != std::string::npos);

  auto old_reader = StateRingReader::attach(path);
  REQUIRE(old_reader.ok());
  const std::uint64_t old_generation = old_reader->generation();
  const pid_t holder_pid = holder->pid();
  kill(holder_pid, SIGKILL);
  holder->wait();
  // Its heartbeat is still fresh, but its process is gone: no reader may call it alive (item 14).
  CHECK(old_reader->check() == WriterLiveness::kGone);
  auto after_kill = StateRingReader::attach(path);
  REQUIRE_FALSE(after_kill.ok());
  CHECK(after_kill.error().code == ErrorCode::kStale);
  CHECK_MESSAGE(after_kill.error().message.find("writer pid " + std::to_string(holder_pid) + " is gone") !=
                    std::string::npos,
                after_kill.error().message);
  auto replaced = StateRingWriter::create(path, small());
  REQUIRE_MESSAGE(replaced.ok(), (replaced.ok() ? "" : replaced.error().message));
  CHECK(replaced->generation() > old_generation);
  // The reader of the old file learns that a new generation sits at the path.
  CHECK(old_reader->check() == WriterLiveness::kRestarted);
  auto new_reader = StateRingReader::attach(path);
  REQUIRE(new_reader.ok());
  CHECK(new_reader->generation() == replaced->generation());
}

TEST_CASE("a dead writer's file (process exited without cleanup) is replaced and readers see the restart") {
  ShmPath path("dead");
  auto dead = ipc::test::spawn({RING_TEST_PEER, "die", path.path});
  REQUIRE(dead);
  const int code = dead->wait();
  REQUIRE_MESSAGE(code == 0, dead->output());
  struct stat st {};
  REQUIRE(lstat(path.path.c_str(), &st) == 0);  // left behind
  RingReaderOptions lax;
  lax.max_heartbeat_age = 0ns;
  auto reader = StateRingReader::attach(path, lax);
  REQUIRE(reader.ok());
  auto w = StateRingWriter::create(path, small());
  REQUIRE_MESSAGE(w.ok(), (w.ok() ? "" : w.error().message));
  CHECK(w->generation() > reader->generation());
  CHECK(reader->check() == WriterLiveness::kRestarted);
}

TEST_CASE("writer restart under a running reader: generation changes, the new file is attachable") {
  ShmPath path("restart");
  std::uint64_t g1 = 0;
  auto reader = [&] {
    auto w = StateRingWriter::create(path, small());
    REQUIRE(w.ok());
    g1 = w->generation();
    auto r = StateRingReader::attach(path);
    REQUIRE(r.ok());
    w->publish(ipc::test::make_checked_record(0));
    return std::move(r.value());
  }();  // writer destroyed: clean exit, file removed
  CHECK(reader.check() == WriterLiveness::kRemoved);
  core::CycleRecord out;
  CHECK(reader.read_next(out).status == ReadStatus::kOk);  // the old mapping stays readable
  auto w2 = StateRingWriter::create(path, small());
  REQUIRE(w2.ok());
  CHECK(reader.check() == WriterLiveness::kRestarted);
  auto r2 = StateRingReader::attach(path);
  REQUIRE(r2.ok());
  CHECK(r2->generation() > g1);
}

TEST_CASE("clean close without unlink: readers see kClosed") {
  ShmPath path("closed");
  {
    RingWriterOptions o = small();
    o.unlink_on_close = false;
    auto w = StateRingWriter::create(path, o);
    REQUIRE(w.ok());
    auto r = StateRingReader::attach(path);
    REQUIRE(r.ok());
    w = StateRingWriter::create(path.path + "-other", small());  // destroys the first writer (move-assign)
    CHECK(r->check() == WriterLiveness::kClosed);
  }
  unlink((path.path + "-other").c_str());
  // The closed ring's pid (this process) is alive, but its writer closed it: a new writer may replace it.
  auto again = StateRingWriter::create(path, small());
  CHECK(again.ok());
}

TEST_CASE("a path that is not a ring is left alone, a symlink is not followed") {
  ShmPath path("notring");
  write_file(path, std::string(8192, 'x'));
  auto w = StateRingWriter::create(path, small());
  REQUIRE_FALSE(w.ok());
  CHECK(w.error().code == ErrorCode::kBadMagic);
  CHECK(read_file(path) == std::string(8192, 'x'));

  ShmPath target("symtarget");
  ShmPath link("symlink");
  write_file(target, "keep");
  REQUIRE(symlink(target.path.c_str(), link.path.c_str()) == 0);
  auto ws = StateRingWriter::create(link, small());
  REQUIRE_FALSE(ws.ok());
  CHECK(ws.error().message.find("symbolic link") != std::string::npos);
  CHECK(read_file(target) == "keep");
  auto rs = StateRingReader::attach(link);
  REQUIRE_FALSE(rs.ok());
  CHECK(rs.error().message.find("symbolic link") != std::string::npos);
}

TEST_CASE(
    "a writer never removes a file that is not its own ring: empty, zeros, short, foreign uid (item 5)") {
  ShmPath path("notours");
  auto expect_refused = [&](const std::string& bytes, uid_t owner, ErrorCode code, const std::string& text) {
    write_file(path, bytes);
    REQUIRE(chown(path.path.c_str(), owner, owner) == 0);
    auto w = StateRingWriter::create(path, small());
    REQUIRE_FALSE(w.ok());
    CHECK(w.error().code == code);
    CHECK_MESSAGE(w.error().message.find(text) != std::string::npos, w.error().message);
    CHECK(w.error().message.find(path.path) != std::string::npos);
    CHECK(read_file(path) == bytes);  // untouched
    struct stat st {};
    REQUIRE(lstat(path.path.c_str(), &st) == 0);
    CHECK(st.st_uid == owner);
  };
  SUBCASE("empty") { expect_refused("", geteuid(), ErrorCode::kBadMagic, "0 bytes"); }
  SUBCASE("zeros") { expect_refused(std::string(16384, '\0'), geteuid(), ErrorCode::kBadMagic, "zero"); }
  SUBCASE("short") { expect_refused("BKSIMRNG", geteuid(), ErrorCode::kBadMagic, "8 bytes"); }
  SUBCASE("another ABI") {
    ShmPath src("abi-src");
    {
      RingWriterOptions o = small();
      o.unlink_on_close = false;
      REQUIRE(StateRingWriter::create(src, o).ok());
    }
    std::string b = read_file(src);
    put_word(b, offsetof(RingHeader, version_major), 2);
    expect_refused(b, geteuid(), ErrorCode::kIncompatibleVersion, "ABI version 2");
  }
  SUBCASE("a valid, closed ring of another uid") {
    ShmPath src("foreign-src");
    {
      RingWriterOptions o = small();
      o.unlink_on_close = false;
      REQUIRE(StateRingWriter::create(src, o).ok());  // closed on destruction: replaceable if it were ours
    }
    if (geteuid() != 0) return;  // chown needs root
    expect_refused(read_file(src), 65534, ErrorCode::kUntrustedOwner, "owned by uid 65534");
  }
}

TEST_CASE(
    "readers refuse a ring owned by a user the daemon is not (item 6), unless that user owns a private dir") {
  if (geteuid() != 0) return;  // chown needs root
  ShmPath path("squat");
  auto w = StateRingWriter::create(path, small());
  REQUIRE(w.ok());
  const std::string bytes = read_file(path);
  ShmPath fake("squat-fake");
  write_file(fake, bytes);  // this process is the writer: alive, fresh heartbeat
  REQUIRE(StateRingReader::attach(fake).ok());
  REQUIRE(chown(fake.path.c_str(), 65534, 65534) == 0);
  auto r = StateRingReader::attach(fake);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::kUntrustedOwner);
  CHECK_MESSAGE(r.error().message.find("owned by uid 65534") != std::string::npos, r.error().message);
  CHECK(r.error().message.find(fake.path) != std::string::npos);

  // In a directory only uid 65534 can write, its file can only be its own: trusted.
  const std::string dir = "/tmp/" + ipc::test::unique_shm_path("own").substr(9);
  REQUIRE(mkdir(dir.c_str(), 0755) == 0);
  REQUIRE(chown(dir.c_str(), 65534, 65534) == 0);
  const std::string inside = dir + "/state";
  write_file(inside, bytes);
  REQUIRE(chown(inside.c_str(), 65534, 65534) == 0);
  CHECK(StateRingReader::attach(inside).ok());
  REQUIRE(chmod(dir.c_str(), 0775) == 0);  // group-writable: no longer private
  CHECK(StateRingReader::attach(inside).error().code == ErrorCode::kUntrustedOwner);
  unlink(inside.c_str());
  rmdir(dir.c_str());
}

TEST_CASE("invalid slot counts are refused") {
  ShmPath path("slots");
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{100}}) {
    auto w = StateRingWriter::create(path, small(n));
    REQUIRE_FALSE(w.ok());
    CHECK(w.error().code == ErrorCode::kInvalidArgument);
  }
}

TEST_CASE("a reader's mapping is read-only: writing to it kills the reader, not the ring") {
  ShmPath path("readonly");
  auto w = StateRingWriter::create(path, small());
  REQUIRE(w.ok());
  w->publish(ipc::test::make_checked_record(0));
  const pid_t pid = fork();
  if (pid == 0) {
    auto r = StateRingReader::attach(path);
    if (!r.ok()) _exit(3);
    auto& head = const_cast<std::atomic<std::uint64_t>&>(r->header().head);
    head.store(999, std::memory_order_relaxed);  // must fault: PROT_READ
    _exit(0);
  }
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFSIGNALED(status));
#if defined(__SANITIZE_ADDRESS__)
  CHECK((WTERMSIG(status) == SIGSEGV || WTERMSIG(status) == SIGABRT));  // ASan reports the SEGV, then aborts
#else
  CHECK(WTERMSIG(status) == SIGSEGV);
#endif
  auto r = StateRingReader::attach(path, oldest());
  REQUIRE(r.ok());
  CHECK(r->head() == 1);
}
