#include "bikesim/ipc/state_ring_writer.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <new>

#include "bikesim/ipc/clock.hpp"
#include "bikesim/ipc/ring_owner.hpp"
#include "posix_util.hpp"

namespace bikesim::ipc {

namespace {

constexpr std::size_t kCounterScalarWords = offsetof(core::LoopCounters, latency_histogram_us) / 8;
static_assert(kCounterScalarWords + core::kLatencyHistogramBins == kLoopCounterWords);

std::uint64_t counter_word(const core::LoopCounters& c, std::size_t i) noexcept {
  std::uint64_t w;
  std::memcpy(&w, reinterpret_cast<const unsigned char*>(&c) + 8 * i, 8);
  return w;
}

// What is at the path already.
struct Existing {
  enum Kind { kStaleRing, kLiveRing, kNotOurs, kError } kind = kError;
  std::uint64_t pid = 0;
  std::uint64_t generation = 0;
  Error error{};  // kNotOurs, kError: why the file is left alone
};

Existing not_ours(const std::string& path, ErrorCode code, const std::string& found) {
  Existing e;
  e.kind = Existing::kNotOurs;
  e.error = {code,
             "state ring path " + path + " exists and " + found +
                 ": bikesimd replaces only a ring file of its own whose writer is gone, and never removes "
                 "anything else; remove it by hand or choose another path"};
  return e;
}

// Classifies the first 256 bytes (identity, head and liveness lines) of a file of ours.
Existing classify_header(const std::string& path, const std::array<std::uint64_t, 32>& words) {
  const auto word = [&words](std::size_t offset) { return words[offset / 8]; };
  const std::uint64_t magic = word(offsetof(RingHeader, magic));
  Existing e;
  e.pid = word(offsetof(RingHeader, writer_pid));
  e.generation = word(offsetof(RingHeader, generation));
  const std::uint64_t start_ticks = word(offsetof(RingHeader, writer_start_ticks));
  if (magic == 0) {
    // A writer still initializing has written its pid (the magic comes last): it owns the file.
    if (e.pid != 0 && detail::process_alive(static_cast<pid_t>(e.pid), start_ticks)) {
      e.kind = Existing::kLiveRing;
      return e;
    }
    return not_ours(path, ErrorCode::kBadMagic,
                    "has no ring magic (its first bytes are zero): not a bikesim state ring");
  }
  if (magic != kRingMagic) {
    return not_ours(path, ErrorCode::kBadMagic,
                    fmt::format("has magic 0x{:016x}, not \"BKSIMRNG\": not a bikesim state ring", magic));
  }
  const std::uint64_t major = word(offsetof(RingHeader, version_major));
  if (major != kRingVersionMajor || word(offsetof(RingHeader, header_size)) != kRingHeaderSize ||
      word(offsetof(RingHeader, slot_size)) != kSlotSize) {
    return not_ours(
        path, ErrorCode::kIncompatibleVersion,
        fmt::format("is a ring of ABI version {} (header {} B, slots {} B), not this bikesimd's {}", major,
                    word(offsetof(RingHeader, header_size)), word(offsetof(RingHeader, slot_size)),
                    kRingVersionMajor));
  }
  if (word(offsetof(RingHeader, writer_closed)) != 0) {
    e.kind = Existing::kStaleRing;  // its writer closed it cleanly
    return e;
  }
  e.kind = detail::process_alive(static_cast<pid_t>(e.pid), start_ticks) ? Existing::kLiveRing
                                                                         : Existing::kStaleRing;
  return e;
}

Existing inspect_existing(const std::string& path) {
  Existing e;
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) {  // vanished meanwhile: treat as stale (create retries)
      e.kind = Existing::kStaleRing;
      return e;
    }
    e.error = {errno == ELOOP ? ErrorCode::kInvalidArgument : ErrorCode::kIo,
               errno == ELOOP ? "state ring " + path + " is a symbolic link; refusing to follow it"
                              : detail::errno_message("cannot open existing state ring", path, errno)};
    return e;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    e.error = {ErrorCode::kInvalidArgument, "state ring path " + path + " exists and is not a regular file"};
    return e;
  }
  if (st.st_uid != geteuid()) {  // not even a valid ring of another user is ours to remove
    close(fd);
    return not_ours(
        path, ErrorCode::kUntrustedOwner,
        "is owned by " + describe_uid(st.st_uid) + ", not by this daemon's " + describe_uid(geteuid()));
  }
  std::array<std::uint64_t, 32> words{};
  const ssize_t n = pread(fd, words.data(), sizeof(words), 0);
  close(fd);
  if (n != static_cast<ssize_t>(sizeof(words))) {
    // Also an empty file: a writer creates and sizes its file at once, so an empty one is someone else's.
    return not_ours(path, ErrorCode::kBadMagic,
                    fmt::format("is {} bytes, too short for a ring header: not a bikesim state ring",
                                std::max<long long>(0, static_cast<long long>(st.st_size))));
  }
  return classify_header(path, words);
}

// Creates the file at `path` (O_EXCL; a stale ring there is unlinked first), sized, moded and given to the
// group.
Result<int> create_ring_file(const std::string& path, const RingWriterOptions& options, std::size_t size,
                             std::uint64_t& previous_generation) {
  int fd = -1;
  for (int attempt = 0; attempt < 3 && fd < 0; ++attempt) {
    fd = open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, options.mode);
    if (fd >= 0) break;
    if (errno != EEXIST) {
      return Error{errno == EACCES || errno == EPERM ? ErrorCode::kPermission : ErrorCode::kIo,
                   detail::errno_message("cannot create state ring", path, errno)};
    }
    const Existing e = inspect_existing(path);
    switch (e.kind) {
      case Existing::kLiveRing:
        return Error{ErrorCode::kInUse, "state ring " + path + " is in use by a running writer (pid " +
                                            std::to_string(e.pid) + "); is another bikesimd running?"};
      case Existing::kNotOurs:
      case Existing::kError: return e.error;
      case Existing::kStaleRing:
        previous_generation = std::max(previous_generation, e.generation);
        spdlog::warn("state ring {}: replacing the file left by a writer that is no longer running (pid {})",
                     path, e.pid);
        // Unlink, never truncate: readers that still map the old file keep valid (stale) memory.
        if (unlink(path.c_str()) != 0 && errno != ENOENT) {
          return Error{errno == EACCES || errno == EPERM ? ErrorCode::kPermission : ErrorCode::kIo,
                       detail::errno_message("cannot remove stale state ring", path, errno)};
        }
        break;
    }
  }
  if (fd < 0) return Error{ErrorCode::kIo, "cannot create state ring " + path + ": it keeps reappearing"};

  auto fail = [&](ErrorCode code, const std::string& what) -> Error {
    const int err = errno;
    close(fd);
    unlink(path.c_str());
    return Error{code, detail::errno_message(what, path, err)};
  };
  if (fchmod(fd, options.mode) != 0) return fail(ErrorCode::kIo, "cannot chmod state ring");
  if (const auto gid = detail::group_id(options.group)) {
    if (fchown(fd, static_cast<uid_t>(-1), *gid) != 0) {
      spdlog::warn("state ring {}: cannot give it to group {}: {}", path, options.group,
                   std::strerror(errno));
    }
  }
  if (ftruncate(fd, static_cast<off_t>(size)) != 0) return fail(ErrorCode::kIo, "cannot size state ring");
  return fd;
}

}  // namespace

Result<StateRingWriter> StateRingWriter::create(const std::string& path, const RingWriterOptions& options) {
  const std::size_t n = options.slot_count;
  if (n < 2 || !std::has_single_bit(n) || n > (std::size_t{1} << 30)) {
    return Error{ErrorCode::kInvalidArgument,
                 "state ring slot_count " + std::to_string(n) + " must be a power of two in [2, 2^30]"};
  }
  StateRingWriter w;
  w.options_ = options;
  w.slot_count_ = n;
  w.mask_ = n - 1;
  if (auto mapped = w.map_new_file(path, nullptr, 0, 0); !mapped) return mapped.error();
  return w;
}

Result<void> StateRingWriter::map_new_file(const std::string& path, void* at,
                                           std::uint64_t previous_generation, std::uint64_t head) {
  const std::size_t size = ring_file_size(slot_count_);
  auto fd = create_ring_file(path, options_, size, previous_generation);
  if (!fd) return fd.error();
  struct stat st {};
  const bool ok = fstat(fd.value(), &st) == 0;
  void* map =
      ok ? mmap(at, size, PROT_READ | PROT_WRITE, MAP_SHARED | (at != nullptr ? MAP_FIXED : 0), fd.value(), 0)
         : MAP_FAILED;
  const int err = errno;
  close(fd.value());
  if (map == MAP_FAILED) {
    unlink(path.c_str());
    return Error{ErrorCode::kIo,
                 detail::errno_message(ok ? "cannot map state ring" : "cannot stat state ring", path, err)};
  }
  // Touch every page now so the RT loop never takes a first-touch page fault.
  auto* bytes = static_cast<unsigned char*>(map);
  for (std::size_t off = 0; off < size; off += kRingPageSize)
    static_cast<volatile unsigned char*>(bytes)[off] = 0;
  generation_ = std::max(previous_generation + 1, realtime_ns());
  init_header(bytes, at == nullptr, head);
  const detail::RingFileId file{st.st_ino, st.st_dev};
  if (at == nullptr) {
    const auto owner =
        options_.unlink_on_close ? detail::RingOwner::kWriterUnlinking : detail::RingOwner::kWriter;
    mapping_ = detail::RingMapping(path, map, size, file, owner);
  } else {
    mapping_.replaced_file(file);  // the same range, now the new file's pages
  }
  return {};
}

void StateRingWriter::init_header(unsigned char* bytes, bool construct, std::uint64_t head) noexcept {
  if (construct) {
    header_ = new (bytes) RingHeader;
    slots_ = bytes + kRingHeaderSize;
    for (std::size_t i = 0; i < slot_count_; ++i) new (slots_ + i * kSlotSize) RingSlot;
  }
  // On a remap (construct = false) the objects live on at the same address, now backed by the new file's zero
  // pages (all-zero is a valid atomic value), and the RT loop keeps publishing meanwhile: it stores only
  // head, the slots, the counters and the heartbeat (its next publish() sets head), and the identity fields
  // below are only stored here.
  RingHeader& h = *header_;
  const auto relaxed = std::memory_order_relaxed;
  const pid_t pid = getpid();
  h.writer_pid.store(static_cast<std::uint64_t>(pid), relaxed);
  h.writer_start_ticks.store(detail::process_start_ticks(pid).value_or(0), relaxed);
  h.header_size.store(kRingHeaderSize, relaxed);
  h.slot_size.store(kSlotSize, relaxed);
  h.slot_count.store(slot_count_, relaxed);
  h.payload_words.store(core::kCycleRecordWords, relaxed);
  h.schema_hash.store(kSchemaHash, relaxed);
  h.generation.store(generation_, relaxed);
  h.created_realtime_ns.store(realtime_ns(), relaxed);
  h.period_ns.store(options_.period_ns, relaxed);
  // The head the private pages had: unless the RT loop's next publish() already set it (it owns head from
  // then on).
  std::uint64_t unset = 0;
  h.head.compare_exchange_strong(unset, head, std::memory_order_release, relaxed);
  h.writer_closed.store(0, relaxed);
  heartbeat_now();
  // Version, then magic, last: a reader that sees the magic (acquire) sees everything above.
  h.version_minor.store(kRingVersionMinor, std::memory_order_release);
  h.version_major.store(kRingVersionMajor, std::memory_order_release);
  h.magic.store(kRingMagic, std::memory_order_release);
}

bool StateRingWriter::lost() const noexcept { return mapping_.lost(); }

Result<void> StateRingWriter::recover() {
  if (!lost()) return {};
  // The truncated file at the path is ours (same inode): remove it, so that create_ring_file makes a new one.
  const std::string path = mapping_.path();
  if (mapping_.path_names_file()) unlink(path.c_str());
  // The private pages hold the head the RT loop published since the truncation (an atomic load, no race).
  const std::uint64_t head = header_->head.load(std::memory_order_acquire);
  if (auto mapped = map_new_file(path, mapping_.address(), generation_, head); !mapped) return mapped.error();
  return {};
}

void StateRingWriter::publish(const core::CycleRecord& record) noexcept {
  const std::uint64_t k = next_;
  auto& s = *std::launder(reinterpret_cast<RingSlot*>(slots_ + (k & mask_) * kSlotSize));
  s.seq.store(2 * k + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  const auto words = std::bit_cast<std::array<std::uint64_t, core::kCycleRecordWords>>(record);
  for (std::size_t i = 0; i < core::kCycleRecordWords; ++i)
    s.words[i].store(words[i], std::memory_order_relaxed);
  s.seq.store(2 * k + 2, std::memory_order_release);
  header_->head.store(k + 1, std::memory_order_release);
  next_ = k + 1;
}

void StateRingWriter::update_counters(const core::LoopCounters& counters) noexcept {
  for (std::size_t i = 0; i < kCounterScalarWords; ++i) {
    header_->counters[i].store(counter_word(counters, i), std::memory_order_relaxed);
  }
  const std::size_t begin = histogram_cursor_;
  const std::size_t end = std::min(begin + kHistogramChunkBins, core::kLatencyHistogramBins);
  for (std::size_t b = begin; b < end; ++b) {
    header_->counters[kCounterScalarWords + b].store(counters.latency_histogram_us[b],
                                                     std::memory_order_relaxed);
  }
  histogram_cursor_ = end == core::kLatencyHistogramBins ? 0 : end;
}

void StateRingWriter::update_counters_full(const core::LoopCounters& counters) noexcept {
  for (std::size_t i = 0; i < kLoopCounterWords; ++i) {
    header_->counters[i].store(counter_word(counters, i), std::memory_order_relaxed);
  }
}

void StateRingWriter::heartbeat(std::uint64_t monotonic_ns, std::uint64_t realtime_ns) noexcept {
  header_->heartbeat_ns.store(monotonic_ns, std::memory_order_relaxed);
  header_->heartbeat_realtime_ns.store(realtime_ns, std::memory_order_relaxed);
}

void StateRingWriter::heartbeat_now() noexcept { heartbeat(monotonic_ns(), realtime_ns()); }

}  // namespace bikesim::ipc
