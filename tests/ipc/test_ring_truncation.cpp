// Truncating a mapped ring file (any process with write access, root included, can): the writer and the
// readers survive through the SIGBUS mapping guard (ipc/src/mapping_guard.hpp), readers learn that it
// happened, the writer maps a new file over the same memory, and a SIGBUS anywhere else still ends the
// process as before. Real files.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#if !defined(__SANITIZE_THREAD__)
#include "allocation_counter.hpp"
#endif
#include "bikesim/ipc/state_ring_reader.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"
#include "ring_test_support.hpp"

using namespace bikesim;
using namespace bikesim::ipc;

namespace {

struct ShmPath {
  std::string path;
  explicit ShmPath(const std::string& tag) : path(bikesim::ipc::test::unique_shm_path(tag)) {}
  ~ShmPath() { unlink(path.c_str()); }
};

core::CycleRecord record_of_cycle(std::uint64_t cycle) {
  core::CycleRecord r{};
  r.cycle = cycle;
  r.t_s = static_cast<double>(cycle) * 1e-3;
  return r;
}

void truncate_file(const std::string& path) {
  const int fd = open(path.c_str(), O_WRONLY);
  REQUIRE(fd >= 0);
  REQUIRE(ftruncate(fd, 0) == 0);
  close(fd);
}

}  // namespace

TEST_CASE(
    "a truncated ring: the writer publishes on, readers see 'truncated', recover() maps a new generation") {
  ShmPath path("truncate");
  RingWriterOptions options;
  options.slot_count = 256;
  auto writer = StateRingWriter::create(path.path, options);
  REQUIRE_MESSAGE(writer, writer.error().message);
  auto reader = StateRingReader::attach(path.path);
  REQUIRE_MESSAGE(reader, reader.error().message);
  for (std::uint64_t k = 0; k < 10; ++k) writer.value().publish(record_of_cycle(k));
  CHECK_FALSE(writer.value().lost());
  CHECK(reader.value().check() == WriterLiveness::kAlive);

  truncate_file(path.path);
  {
    // The first store into the vanished pages raises SIGBUS; the guard's replacement takes it without
    // allocating.
#if !defined(__SANITIZE_THREAD__)
    bikesim::test::AllocationCounter counter;
#endif
    for (std::uint64_t k = 10; k < 300; ++k) writer.value().publish(record_of_cycle(k));
#if !defined(__SANITIZE_THREAD__)
    CHECK(counter.allocations() == 0);
#endif
  }
  CHECK(writer.value().lost());
  CHECK(writer.value().published() == 300);

  core::CycleRecord out{};
  (void)reader.value().read_next(out);  // touches the vanished pages: SIGBUS, taken by the guard
  CHECK(reader.value().truncated());
  CHECK(reader.value().check() == WriterLiveness::kTruncated);
  CHECK(to_string(WriterLiveness::kTruncated) == "truncated");

  const std::uint64_t old_generation = writer.value().generation();
  auto recovered = writer.value().recover();
  REQUIRE_MESSAGE(recovered, recovered.error().message);
  CHECK_FALSE(writer.value().lost());
  CHECK(writer.value().generation() > old_generation);
  CHECK(reader.value().check() ==
        WriterLiveness::kTruncated);  // the old reader stays detached until it reattaches

  auto fresh = StateRingReader::attach(path.path);
  REQUIRE_MESSAGE(fresh, fresh.error().message);
  CHECK(fresh.value().generation() == writer.value().generation());
  writer.value().publish(record_of_cycle(300));
  REQUIRE(fresh.value().read_next(out).status == ReadStatus::kOk);
  CHECK(out.cycle == 300);
  CHECK(fresh.value().check() == WriterLiveness::kAlive);
}

TEST_CASE("recover() without a truncation changes nothing") {
  ShmPath path("truncate-none");
  auto writer = StateRingWriter::create(path.path);
  REQUIRE(writer);
  const std::uint64_t generation = writer.value().generation();
  REQUIRE(writer.value().recover());
  CHECK(writer.value().generation() == generation);
}

TEST_CASE("a SIGBUS outside the guarded rings still ends the process with SIGBUS") {
  ShmPath ring_path("truncate-guard");
  auto writer =
      StateRingWriter::create(ring_path.path);  // installs the guard in this process (and the child)
  REQUIRE(writer);
  ShmPath other("truncate-other");
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const int fd = open(other.path.c_str(), O_RDWR | O_CREAT, 0600);
    if (fd < 0 || ftruncate(fd, 4096) != 0) _exit(42);
    auto* p = static_cast<volatile char*>(mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0));
    if (ftruncate(fd, 0) != 0) _exit(43);
    p[0] = 1;  // beyond the end of the file: SIGBUS, not one of ours
    _exit(0);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  // The store never silently succeeds: the handler installed before the guard gets the signal. That is the
  // default action (death by SIGBUS) in a plain build; under ASan/TSan it is the sanitizer's handler, which
  // reports and exits.
  const bool store_succeeded = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  const bool setup_failed = WIFEXITED(status) && (WEXITSTATUS(status) == 42 || WEXITSTATUS(status) == 43);
  REQUIRE_FALSE(store_succeeded);
  REQUIRE_FALSE(setup_failed);
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  REQUIRE(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGBUS);
#endif
}
