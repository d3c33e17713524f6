// Fuzz target: a reader attaching to a state-ring file of arbitrary bytes (ipc/src/state_ring_reader.cpp), as
// any tool does with whatever is at the ring path. The input becomes the file; attach either fails with a
// message, or the reader's every call (read_next until empty, latest, counters, check, seeks) returns without
// a crash, a hang or a read outside the mapping (ASan+UBSan in the fuzz build).
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "bikesim/ipc/state_ring_reader.hpp"
#include "fuzz_check.hpp"

namespace {
const std::string& file_path() {
  static const std::string path = "/dev/shm/bikesim-fuzz-ring-" + std::to_string(getpid());
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = file_path();
  unlink(path.c_str());
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  FUZZ_CHECK(fd >= 0);
  FUZZ_CHECK(size == 0 || write(fd, data, size) == static_cast<ssize_t>(size));
  close(fd);
  bikesim::ipc::RingReaderOptions options;
  options.max_heartbeat_age = std::chrono::nanoseconds(0);  // a file's heartbeat is whatever the bytes say
  options.from_oldest = (size % 2) == 0;
  auto reader = bikesim::ipc::StateRingReader::attach(path, options);
  if (!reader) {
    FUZZ_CHECK(!reader.error().message.empty() && reader.error().message.size() <= 4096);
  } else {
    auto& r = reader.value();
    bikesim::core::CycleRecord out{};
    for (int i = 0; i < 4096; ++i) {  // bounded: a ring of garbage must not keep a reader busy forever
      if (r.read_next(out).status == bikesim::ipc::ReadStatus::kEmpty) break;
    }
    (void)r.latest(out);
    (void)r.counters();
    (void)r.check();
    r.seek_to_oldest();
    (void)r.read_next(out);
    r.seek_to_newest();
    (void)r.read_next(out);
  }
  unlink(path.c_str());
  return 0;
}
