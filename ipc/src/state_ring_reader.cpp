#include "bikesim/ipc/state_ring_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <thread>

#include "bikesim/ipc/clock.hpp"
#include "bikesim/ipc/ring_owner.hpp"
#include "posix_util.hpp"

namespace bikesim::ipc {

std::string_view to_string(ReadStatus s) {
  switch (s) {
    case ReadStatus::kOk: return "ok";
    case ReadStatus::kEmpty: return "empty";
    case ReadStatus::kLapped: return "lapped";
    case ReadStatus::kTorn: return "torn";
  }
  return "unknown";
}

std::string_view to_string(WriterLiveness s) {
  switch (s) {
    case WriterLiveness::kAlive: return "alive";
    case WriterLiveness::kClosed: return "closed";
    case WriterLiveness::kStale: return "stale";
    case WriterLiveness::kRemoved: return "removed";
    case WriterLiveness::kRestarted: return "restarted";
    case WriterLiveness::kTruncated: return "truncated";
    case WriterLiveness::kGone: return "writer process gone";
  }
  return "unknown";
}

namespace {

constexpr auto kAcquire = std::memory_order_acquire;
constexpr auto kRelaxed = std::memory_order_relaxed;

std::string hex(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof(buf), "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

namespace {

// The file at `path`, opened read-only and checked before a byte of it is believed: a regular file, not a
// symlink, its owner trusted (§13), at least a header long. `retry` when waiting for a starting writer may
// help.
Result<int> open_ring_file(const std::string& path, struct stat& st, bool& retry) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    retry = err == ENOENT;
    if (err == ENOENT)
      return Error{ErrorCode::kMissing, "state ring " + path + " does not exist: is bikesimd running?"};
    if (err == EACCES || err == EPERM) {
      return Error{ErrorCode::kPermission, detail::errno_message("cannot open state ring", path, err) +
                                               " (readers need to be in group bikesim)"};
    }
    if (err == ELOOP) {
      return Error{ErrorCode::kInvalidArgument,
                   "state ring " + path + " is a symbolic link; refusing to follow it"};
    }
    return Error{ErrorCode::kIo, detail::errno_message("cannot open state ring", path, err)};
  }
  auto fail = [&](Error e) {
    close(fd);
    return e;
  };
  if (fstat(fd, &st) != 0)
    return fail({ErrorCode::kIo, detail::errno_message("cannot stat state ring", path, errno)});
  if (!S_ISREG(st.st_mode))
    return fail({ErrorCode::kInvalidArgument, "state ring " + path + " is not a regular file"});
  if (std::string why = untrusted_ring_owner(path, st.st_uid); !why.empty()) {
    return fail({ErrorCode::kUntrustedOwner, std::move(why)});
  }
  const auto file_size = static_cast<std::size_t>(st.st_size);
  if (file_size < kRingHeaderSize) {
    // A writer creates the file empty and sizes it right away: an empty file may be a writer starting.
    retry = true;
    return fail(
        {file_size == 0 ? ErrorCode::kNotReady : ErrorCode::kTooSmall,
         "state ring " + path + " is " + std::to_string(file_size) + " bytes, smaller than the " +
             std::to_string(kRingHeaderSize) + "-byte header" +
             (file_size == 0 ? " (the writer may still be creating it)" : " (truncated or not a ring)")});
  }
  return fd;
}

// The header's ABI: magic, version, geometry, the size it declares, the record schema.
Result<void> check_ring_header(const std::string& path, const RingHeader& h, std::size_t file_size,
                               bool& retry) {
  const std::uint64_t magic = h.magic.load(kAcquire);
  if (magic == 0) {
    retry = true;
    return Error{ErrorCode::kNotReady, "state ring " + path + " is not initialized yet (magic is 0)"};
  }
  if (magic != kRingMagic) {
    return Error{ErrorCode::kBadMagic, "state ring " + path + " has magic " + hex(magic) + ", expected " +
                                           hex(kRingMagic) + " (\"BKSIMRNG\"): not a bikesim state ring"};
  }
  const std::uint64_t major = h.version_major.load(kRelaxed), minor = h.version_minor.load(kRelaxed);
  if (major != kRingVersionMajor) {
    return Error{ErrorCode::kIncompatibleVersion,
                 "state ring " + path + " has ABI version " + std::to_string(major) + "." +
                     std::to_string(minor) + "; this tool reads major version " +
                     std::to_string(kRingVersionMajor) + " (update bikesimctl or bikesimd)"};
  }
  const std::uint64_t header_size = h.header_size.load(kRelaxed), slot_size = h.slot_size.load(kRelaxed);
  const std::uint64_t slot_count = h.slot_count.load(kRelaxed),
                      payload_words = h.payload_words.load(kRelaxed);
  if (header_size < sizeof(RingHeader) || header_size % kRingPageSize != 0 ||
      slot_size < 8 * (1 + payload_words) || slot_size % 64 != 0 || slot_count < 2 ||
      !std::has_single_bit(slot_count) || payload_words != core::kCycleRecordWords ||
      slot_count > (std::uint64_t{1} << 30) || slot_size > (std::uint64_t{1} << 20)) {
    return Error{ErrorCode::kBadLayout, "state ring " + path + " has an inconsistent header: header_size " +
                                            std::to_string(header_size) + ", slot_size " +
                                            std::to_string(slot_size) + ", slot_count " +
                                            std::to_string(slot_count) + ", payload_words " +
                                            std::to_string(payload_words) + " (expected " +
                                            std::to_string(core::kCycleRecordWords) + ")"};
  }
  const std::uint64_t declared = header_size + slot_size * slot_count;
  if (file_size < declared) {
    return Error{ErrorCode::kTooSmall, "state ring " + path + " is " + std::to_string(file_size) +
                                           " bytes but its header declares " + std::to_string(declared) +
                                           " (truncated)"};
  }
  if (h.schema_hash.load(kRelaxed) != kSchemaHash) {
    return Error{ErrorCode::kSchemaMismatch,
                 "state ring " + path + " has record schema " + hex(h.schema_hash.load(kRelaxed)) +
                     ", this tool expects " + hex(kSchemaHash) +
                     " (bikesimd and this tool were built from different CycleRecord definitions)"};
  }
  return {};
}

}  // namespace

Result<StateRingReader> StateRingReader::attach(const std::string& path, const RingReaderOptions& options) {
  const auto deadline = std::chrono::steady_clock::now() + options.wait_for_writer;
  for (;;) {
    bool retry = false;
    auto attached = attach_once(path, options, retry);
    if (attached || !retry || std::chrono::steady_clock::now() >= deadline) return attached;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

Result<StateRingReader> StateRingReader::attach_once(const std::string& path,
                                                     const RingReaderOptions& options, bool& retry) {
  struct stat st {};
  auto fd = open_ring_file(path, st, retry);
  if (!fd) return fd.error();
  const auto file_size = static_cast<std::size_t>(st.st_size);
  void* map = mmap(nullptr, file_size, PROT_READ, MAP_SHARED, fd.value(), 0);
  const int err = errno;
  close(fd.value());
  if (map == MAP_FAILED)
    return Error{ErrorCode::kIo, detail::errno_message("cannot map state ring", path, err)};
  StateRingReader r;  // from here its destructor unmaps on every error
  r.mapping_ = detail::RingMapping(path, map, file_size, {st.st_ino, st.st_dev}, detail::RingOwner::kReader);
  r.header_ = static_cast<const RingHeader*>(map);
  r.max_heartbeat_age_ = options.max_heartbeat_age;
  const RingHeader& h = *r.header_;
  if (auto ok = check_ring_header(path, h, file_size, retry); !ok) return ok.error();
  r.slots_ = static_cast<const unsigned char*>(map) + h.header_size.load(kRelaxed);
  r.slot_size_ = h.slot_size.load(kRelaxed);
  r.slot_count_ = h.slot_count.load(kRelaxed);
  r.mask_ = r.slot_count_ - 1;
  r.generation_ = h.generation.load(kRelaxed);
  const bool live_check = options.max_heartbeat_age.count() > 0 && !h.writer_closed.load(kRelaxed);
  if (live_check && !r.writer_alive()) {
    // A killed daemon's heartbeat stays fresh for up to max_heartbeat_age: its pid is the faster truth.
    return Error{ErrorCode::kStale, "state ring " + path + ": writer pid " +
                                        std::to_string(h.writer_pid.load(kRelaxed)) +
                                        " is gone (bikesimd was killed or crashed)"};
  }
  if (live_check && r.heartbeat_age_ns() > static_cast<std::uint64_t>(options.max_heartbeat_age.count())) {
    return Error{ErrorCode::kStale, "state ring " + path + ": heartbeat is " +
                                        std::to_string(r.heartbeat_age_ns() / 1'000'000) +
                                        " ms old (writer pid " + std::to_string(h.writer_pid.load(kRelaxed)) +
                                        "): bikesimd is not running or hung"};
  }
  if (options.from_oldest) {
    r.seek_to_oldest();
  } else {
    r.seek_to_newest();
  }
  return r;
}

const RingSlot& StateRingReader::slot(std::uint64_t index) const noexcept {
  return *std::launder(reinterpret_cast<const RingSlot*>(slots_ + (index & mask_) * slot_size_));
}

std::uint64_t StateRingReader::head() const noexcept { return header_->head.load(kAcquire); }
std::uint64_t StateRingReader::writer_pid() const noexcept { return header_->writer_pid.load(kRelaxed); }
std::uint64_t StateRingReader::period_ns() const noexcept { return header_->period_ns.load(kRelaxed); }
std::uint64_t StateRingReader::version_minor() const noexcept {
  return header_->version_minor.load(kRelaxed);
}

std::uint64_t StateRingReader::heartbeat_age_ns() const noexcept {
  const std::uint64_t beat = header_->heartbeat_ns.load(kRelaxed);
  const std::uint64_t now = monotonic_ns();
  return now > beat ? now - beat : 0;
}

void StateRingReader::seek_to_newest() noexcept { cursor_ = head(); }

void StateRingReader::seek_to_oldest() noexcept {
  const std::uint64_t h = head();
  // Sample h - N is the one the writer overwrites next: start one after it so the first read is not a sure
  // loss.
  cursor_ = h >= slot_count_ ? h - slot_count_ + 1 : 0;
}

ReadResult StateRingReader::read_next(core::CycleRecord& out) noexcept {
  ReadResult result;
  const std::uint64_t h = header_->head.load(kAcquire);
  if (cursor_ >= h) {
    result.status = ReadStatus::kEmpty;
    return result;
  }
  // Samples older than h - N are certainly overwritten (their slots hold newer samples).
  if (h - cursor_ > slot_count_) {
    result.lost = h - slot_count_ - cursor_;
    cursor_ = h - slot_count_;
    lost_ += result.lost;
    result.status = ReadStatus::kLapped;
    return result;
  }
  const RingSlot& s = slot(cursor_);
  const std::uint64_t expected = 2 * cursor_ + 2;
  const std::uint64_t s1 = s.seq.load(kAcquire);
  if (s1 != expected) {
    // s1 > expected: the slot already holds a newer sample (or is being rewritten with one): ours is gone.
    // s1 < expected cannot happen for a published sample (head is stored after seq); treat it the same way so
    // a corrupted slot can never stall the reader.
    result.lost = 1;
    ++cursor_;
    ++lost_;
    result.status = ReadStatus::kLapped;
    return result;
  }
  std::array<std::uint64_t, core::kCycleRecordWords> words;
  for (std::size_t i = 0; i < core::kCycleRecordWords; ++i) words[i] = s.words[i].load(kRelaxed);
  if (hook_ != nullptr) hook_(hook_context_);
  std::atomic_thread_fence(kAcquire);
  const std::uint64_t s2 = s.seq.load(kRelaxed);
  if (s2 != s1) {
    result.lost = 1;
    ++cursor_;
    ++lost_;
    ++torn_;
    result.status = ReadStatus::kTorn;
    return result;
  }
  out = std::bit_cast<core::CycleRecord>(words);
  ++cursor_;
  ++accepted_;
  result.status = ReadStatus::kOk;
  return result;
}

bool StateRingReader::latest(core::CycleRecord& out) const noexcept {
  for (int attempt = 0; attempt < 8; ++attempt) {
    const std::uint64_t h = header_->head.load(kAcquire);
    if (h == 0) return false;
    const std::uint64_t k = h - 1;
    const RingSlot& s = slot(k);
    const std::uint64_t s1 = s.seq.load(kAcquire);
    if (s1 != 2 * k + 2) continue;
    std::array<std::uint64_t, core::kCycleRecordWords> words;
    for (std::size_t i = 0; i < core::kCycleRecordWords; ++i) words[i] = s.words[i].load(kRelaxed);
    std::atomic_thread_fence(kAcquire);
    if (s.seq.load(kRelaxed) != s1) continue;
    out = std::bit_cast<core::CycleRecord>(words);
    return true;
  }
  return false;
}

core::LoopCounters StateRingReader::counters() const noexcept {
  std::array<std::uint64_t, kLoopCounterWords> words;
  for (std::size_t i = 0; i < kLoopCounterWords; ++i) words[i] = header_->counters[i].load(kRelaxed);
  core::LoopCounters c;
  std::memcpy(static_cast<void*>(&c), words.data(), sizeof(c));
  return c;
}

bool StateRingReader::writer_alive() const {
  return detail::process_alive(static_cast<pid_t>(header_->writer_pid.load(kRelaxed)),
                               header_->writer_start_ticks.load(kRelaxed));
}

bool StateRingReader::truncated() const noexcept { return mapping_.lost(); }

WriterLiveness StateRingReader::check() const {
  if (truncated()) return WriterLiveness::kTruncated;
  struct stat st {};
  if (lstat(path().c_str(), &st) != 0) return WriterLiveness::kRemoved;
  if (st.st_ino != mapping_.file().inode || st.st_dev != mapping_.file().device)
    return WriterLiveness::kRestarted;
  if (header_->writer_closed.load(kAcquire) != 0) return WriterLiveness::kClosed;
  if (max_heartbeat_age_.count() > 0 && !writer_alive()) return WriterLiveness::kGone;
  if (max_heartbeat_age_.count() > 0 &&
      heartbeat_age_ns() > static_cast<std::uint64_t>(max_heartbeat_age_.count())) {
    return WriterLiveness::kStale;
  }
  return WriterLiveness::kAlive;
}

}  // namespace bikesim::ipc
