#pragma once
// Writes CycleRecords as CSV (docs/design.md §10): a header row of the X-macro column names, then one row per record;
// doubles in shortest round-trip form (full precision), integers as integers. Used by `bikesimctl record` and
// `bikesim simulate`. Not for the RT thread (buffered stdio).
#include <cstdio>
#include <string>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/ipc/result.hpp"

namespace bikesim::ipc {

class CsvRecordWriter {
 public:
  CsvRecordWriter() = default;
  CsvRecordWriter(const CsvRecordWriter&) = delete;
  CsvRecordWriter& operator=(const CsvRecordWriter&) = delete;
  CsvRecordWriter(CsvRecordWriter&& other) noexcept;
  CsvRecordWriter& operator=(CsvRecordWriter&& other) noexcept;
  ~CsvRecordWriter();  // closes (errors lost: call close() to see them)

  // Creates/truncates `path` ("-" = stdout) and writes the header row.
  [[nodiscard]] Result<void> open(const std::string& path);
  // One row. False once a write failed (the error is reported by flush()/close()).
  bool write(const core::CycleRecord& record);
  [[nodiscard]] Result<void> flush();
  [[nodiscard]] Result<void> close();

  [[nodiscard]] bool is_open() const noexcept { return file_ != nullptr; }
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }

  // "t_s,cycle,...,stamp_ns" (no newline).
  [[nodiscard]] static std::string header();
  // One row (no newline).
  [[nodiscard]] static std::string row(const core::CycleRecord& record);

 private:
  std::FILE* file_ = nullptr;
  bool owns_file_ = false;
  bool failed_ = false;
  int error_ = 0;
  std::size_t rows_ = 0;
  std::string path_;
};

}  // namespace bikesim::ipc
