#include "bikesim/ipc/csv_record_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <utility>

#include "posix_util.hpp"
#include "shortest_double.hpp"

namespace bikesim::ipc {

namespace {

constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

// The shortest form that round-trips, as std::to_chars without a precision writes it (C++17 [charconv]).
inline char* put(char* out, double v) noexcept { return detail::to_chars_shortest(out, v); }
inline char* put(char* out, std::uint64_t v) noexcept { return std::to_chars(out, out + 32, v).ptr; }

// O_EXCL first, so a file that appears meanwhile is never truncated; an existing non-regular file (a device,
// a FIFO) is opened as it is.
int open_output(const std::string& path, bool overwrite, int& err) {
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd >= 0 || errno != EEXIST) {
    err = errno;
    return fd;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && !overwrite) {
    err = EEXIST;
    return -1;
  }
  fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | (S_ISREG(st.st_mode) ? O_TRUNC : 0));
  err = errno;
  return fd;
}

// A double through the cache: the previous text when the bits are the same (so -0.0, 0.0 and every NaN keep
// their own text), else to_chars and remember it.
inline char* put_cached(char* out, double v, std::size_t column,
                        CsvRecordWriter::ColumnCache& cache) noexcept {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  const std::size_t n = cache.length[column];
  if (n != 0 && cache.bits[column] == bits) {
    std::memcpy(out, cache.text[column], CsvRecordWriter::ColumnCache::kTextBytes);  // fixed size: one move
    return out + n;
  }
  char* end = put(out, v);
  cache.bits[column] = bits;
  cache.length[column] = static_cast<unsigned char>(end - out);
  std::memcpy(cache.text[column], out, static_cast<std::size_t>(end - out));
  return end;
}
inline char* put_cached(char* out, std::uint64_t v, std::size_t, CsvRecordWriter::ColumnCache&) noexcept {
  return put(out, v);
}

}  // namespace

char* CsvRecordWriter::format_row_cached(char* out, const core::CycleRecord& r, ColumnCache& cache) noexcept {
  std::size_t column = 0;
#define BIKESIM_CSV_FIELD(type, name, column_name) \
  out = put_cached(out, r.name, column++, cache);  \
  *out++ = ',';
  BIKESIM_CYCLE_RECORD_FIELDS(BIKESIM_CSV_FIELD)
#undef BIKESIM_CSV_FIELD
  out[-1] = '\n';
  return out;
}

char* CsvRecordWriter::format_row(char* out, const core::CycleRecord& r) noexcept {
#define BIKESIM_CSV_FIELD(type, name, column) \
  out = put(out, r.name);                     \
  *out++ = ',';
  BIKESIM_CYCLE_RECORD_FIELDS(BIKESIM_CSV_FIELD)
#undef BIKESIM_CSV_FIELD
  out[-1] = '\n';
  return out;
}

std::string CsvRecordWriter::header() {
  std::string h;
#define BIKESIM_CSV_COLUMN(type, name, column) \
  if (!h.empty()) h += ',';                    \
  h += column;
  BIKESIM_CYCLE_RECORD_FIELDS(BIKESIM_CSV_COLUMN)
#undef BIKESIM_CSV_COLUMN
  return h;
}

std::string CsvRecordWriter::row(const core::CycleRecord& record) {
  char buf[kMaxRowBytes];
  const char* end = format_row(buf, record);
  return std::string(static_cast<const char*>(buf), end - 1);
}

CsvRecordWriter::CsvRecordWriter(CsvRecordWriter&& other) noexcept { *this = std::move(other); }

CsvRecordWriter& CsvRecordWriter::operator=(CsvRecordWriter&& other) noexcept {
  if (this != &other) {
    (void)close();
    fd_ = std::exchange(other.fd_, -1);
    owns_fd_ = other.owns_fd_;
    failed_ = other.failed_;
    discard_ = std::exchange(other.discard_, false);
    error_ = other.error_;
    rows_ = other.rows_;
    buffer_ = std::move(other.buffer_);
    used_ = std::exchange(other.used_, 0);
    path_ = std::move(other.path_);
    cache_ = other.cache_;
  }
  return *this;
}

CsvRecordWriter::~CsvRecordWriter() { (void)close(); }

Result<void> CsvRecordWriter::open(const std::string& path, CsvOpenOptions options) {
  if (fd_ >= 0) return Error{ErrorCode::kInvalidArgument, "CSV writer already open on " + path_};
  path_ = path;
  failed_ = false;
  error_ = 0;
  rows_ = 0;
  used_ = 0;
  cache_ = ColumnCache{};
  if (path == "-") {
    fd_ = STDOUT_FILENO;
    owns_fd_ = false;
  } else {
    int err = 0;
    fd_ = open_output(path, options.overwrite, err);
    if (fd_ < 0) {
      if (err == EEXIST) {
        return Error{ErrorCode::kExists,
                     path + " exists; recordings are never overwritten (use --force to replace it)"};
      }
      return Error{err == EACCES ? ErrorCode::kPermission : ErrorCode::kIo,
                   detail::errno_message("cannot create CSV file", path, err)};
    }
    owns_fd_ = true;
  }
  buffer_.resize(kBufferBytes);
  const std::string h = header() + "\n";
  std::memcpy(buffer_.data(), h.data(), h.size());
  used_ = h.size();
  return {};
}

bool CsvRecordWriter::drain() noexcept {
  std::size_t done = 0;
  while (done < used_) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, used_ - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed_ = true;
      error_ = n < 0 ? errno : EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  used_ = 0;
  return true;
}

bool CsvRecordWriter::write(const core::CycleRecord& record) {
  if (discard_) {
    ++rows_;
    return true;
  }
  if (fd_ < 0 || failed_) return false;
  if (buffer_.size() - used_ < kMaxRowBytes && !drain()) return false;
  used_ =
      static_cast<std::size_t>(format_row_cached(buffer_.data() + used_, record, cache_) - buffer_.data());
  ++rows_;
  return true;
}

Result<void> CsvRecordWriter::flush() {
  if (discard_) return {};
  if (fd_ < 0) return Error{ErrorCode::kInvalidArgument, "CSV writer is not open"};
  if (!failed_) (void)drain();
  if (failed_) return Error{ErrorCode::kIo, detail::errno_message("cannot write CSV file", path_, error_)};
  return {};
}

Result<void> CsvRecordWriter::close() {
  discard_ = false;
  if (fd_ < 0) return {};
  Result<void> result = flush();
  if (owns_fd_ && ::close(fd_) != 0 && result.ok()) {
    result = Error{ErrorCode::kIo, detail::errno_message("cannot close CSV file", path_, errno)};
  }
  fd_ = -1;
  return result;
}

}  // namespace bikesim::ipc
