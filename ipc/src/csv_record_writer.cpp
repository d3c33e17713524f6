#include "bikesim/ipc/csv_record_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <iterator>
#include <utility>

#include "posix_util.hpp"

namespace bikesim::ipc {

namespace {

template <class Out>
void append_row(Out out, const core::CycleRecord& r) {
  bool first = true;
  // fmt's "{}" for double is the shortest representation that round-trips (no precision lost).
#define BIKESIM_CSV_FIELD(type, name, column)        \
  if (!first) *out++ = ',';                          \
  first = false;                                     \
  out = fmt::format_to(out, "{}", r.name);
  BIKESIM_CYCLE_RECORD_FIELDS(BIKESIM_CSV_FIELD)
#undef BIKESIM_CSV_FIELD
}

}  // namespace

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
  std::string s;
  append_row(std::back_inserter(s), record);
  return s;
}

CsvRecordWriter::CsvRecordWriter(CsvRecordWriter&& other) noexcept { *this = std::move(other); }

CsvRecordWriter& CsvRecordWriter::operator=(CsvRecordWriter&& other) noexcept {
  if (this != &other) {
    (void)close();
    file_ = std::exchange(other.file_, nullptr);
    owns_file_ = other.owns_file_;
    failed_ = other.failed_;
    error_ = other.error_;
    rows_ = other.rows_;
    path_ = std::move(other.path_);
  }
  return *this;
}

CsvRecordWriter::~CsvRecordWriter() { (void)close(); }

Result<void> CsvRecordWriter::open(const std::string& path) {
  if (file_ != nullptr) return Error{ErrorCode::kInvalidArgument, "CSV writer already open on " + path_};
  path_ = path;
  failed_ = false;
  error_ = 0;
  rows_ = 0;
  if (path == "-") {
    file_ = stdout;
    owns_file_ = false;
  } else {
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) {
      return Error{errno == EACCES ? ErrorCode::kPermission : ErrorCode::kIo,
                   detail::errno_message("cannot create CSV file", path, errno)};
    }
    owns_file_ = true;
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
  }
  const std::string h = header() + "\n";
  if (std::fwrite(h.data(), 1, h.size(), file_) != h.size()) {
    failed_ = true;
    error_ = errno;
  }
  return {};
}

bool CsvRecordWriter::write(const core::CycleRecord& record) {
  if (file_ == nullptr || failed_) return false;
  fmt::memory_buffer buf;
  append_row(std::back_inserter(buf), record);
  buf.push_back('\n');
  if (std::fwrite(buf.data(), 1, buf.size(), file_) != buf.size()) {
    failed_ = true;
    error_ = errno;
    return false;
  }
  ++rows_;
  return true;
}

Result<void> CsvRecordWriter::flush() {
  if (file_ == nullptr) return Error{ErrorCode::kInvalidArgument, "CSV writer is not open"};
  if (!failed_ && std::fflush(file_) != 0) {
    failed_ = true;
    error_ = errno;
  }
  if (failed_) return Error{ErrorCode::kIo, detail::errno_message("cannot write CSV file", path_, error_)};
  return {};
}

Result<void> CsvRecordWriter::close() {
  if (file_ == nullptr) return {};
  Result<void> result = flush();
  if (owns_file_ && std::fclose(file_) != 0 && result.ok()) {
    result = Error{ErrorCode::kIo, detail::errno_message("cannot close CSV file", path_, errno)};
  }
  file_ = nullptr;
  return result;
}

}  // namespace bikesim::ipc
