#pragma once
// Writes CycleRecords as CSV (docs/design.md §10): a header row of the X-macro column names, then one row per
// record; doubles in the shortest form that round-trips (std::to_chars), integers as integers. Used by
// `bikesimctl record`, `bikesim simulate` and the run folders. Rows are formatted into a 1 MiB buffer and
// written with write(2) in big blocks. An existing regular file is never replaced unless `overwrite` is set.
// Not for the RT thread.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/ipc/result.hpp"

namespace bikesim::ipc {

struct CsvOpenOptions {
  bool overwrite =
      false;  // replace an existing regular file (--force); devices such as /dev/null are always fine
};

class CsvRecordWriter {
 public:
  CsvRecordWriter() = default;
  CsvRecordWriter(const CsvRecordWriter&) = delete;
  CsvRecordWriter& operator=(const CsvRecordWriter&) = delete;
  CsvRecordWriter(CsvRecordWriter&& other) noexcept;
  CsvRecordWriter& operator=(CsvRecordWriter&& other) noexcept;
  ~CsvRecordWriter();  // closes (errors lost: call close() to see them)

  // Creates `path` ("-" = stdout) and writes the header row. An existing regular file is an error
  // (ErrorCode::kExists) naming the path, unless options.overwrite.
  [[nodiscard]] Result<void> open(const std::string& path, CsvOpenOptions options = {});
  // A writer that formats nothing and writes nothing, but counts rows (benchmarks: the loop without the CSV).
  void open_discard() noexcept {
    discard_ = true;
    rows_ = 0;
  }
  // One row. False once a write failed (the error is reported by flush()/close()).
  bool write(const core::CycleRecord& record);
  [[nodiscard]] Result<void> flush();
  [[nodiscard]] Result<void> close();

  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0 || discard_; }
  [[nodiscard]] bool discards() const noexcept { return discard_; }
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }

  // "t_s,cycle,...,stamp_ns" (no newline).
  [[nodiscard]] static std::string header();
  // One row (no newline).
  [[nodiscard]] static std::string row(const core::CycleRecord& record);
  // Appends one row and its newline at `out` (at least kMaxRowBytes free); returns the end.
  static char* format_row(char* out, const core::CycleRecord& record) noexcept;
  static constexpr std::size_t kMaxRowBytes = 32 * core::kCycleRecordWords;

  // The text of each double column of the previous row, reused while its bits do not change (most columns of
  // a recording are constant for long stretches: speed, the perturbation torques, the codes). The output is
  // the same bytes as format_row.
  struct ColumnCache {
    static constexpr std::size_t kTextBytes = 32;
    std::uint64_t bits[core::kCycleRecordWords] = {};
    char text[core::kCycleRecordWords][kTextBytes] = {};
    unsigned char length[core::kCycleRecordWords] = {};  // 0: nothing cached
  };
  // As format_row, with `cache` (the previous row of the same writer).
  static char* format_row_cached(char* out, const core::CycleRecord& record, ColumnCache& cache) noexcept;

 private:
  bool drain() noexcept;

  int fd_ = -1;
  bool discard_ = false;
  bool owns_fd_ = false;
  bool failed_ = false;
  int error_ = 0;
  std::size_t rows_ = 0;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  std::string path_;
  ColumnCache cache_;
};

}  // namespace bikesim::ipc
