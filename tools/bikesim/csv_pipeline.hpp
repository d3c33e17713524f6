#pragma once
// `bikesim simulate`'s CSV on a second thread: the simulation hands batches of records over (double-buffered)
// and a writer thread formats and writes them, so the wall time is that of the slower of the two instead of
// their sum (the machine has 2 cores; the loop and the shortest round-trip formatting cost about the same).
// Rows, their order and the bytes are those of CsvRecordWriter. Offline only: it allocates and locks.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

#include "bikesim/core/cycle_record.hpp"
#include "bikesim/ipc/csv_record_writer.hpp"

namespace bikesim::tools {

class CsvPipeline {
 public:
  static constexpr std::size_t kBatchRecords = 4096;

  // Takes an open writer (or an open_discard one: then records are only counted, on this thread).
  explicit CsvPipeline(ipc::CsvRecordWriter writer);
  CsvPipeline(const CsvPipeline&) = delete;
  CsvPipeline& operator=(const CsvPipeline&) = delete;
  ~CsvPipeline();  // finishes (errors lost: call finish() to see them)

  // Queues one record; false once a write of the writer thread has failed (the caller stops the run).
  bool write(const core::CycleRecord& record);
  // Writes what is queued, stops the thread, closes the writer; the writer's error if any.
  [[nodiscard]] ipc::Result<void> finish();
  // Rows written; only after finish() (the writer thread owns the writer until then).
  [[nodiscard]] std::size_t rows() const;

 private:
  void hand_over();
  void run();

  ipc::CsvRecordWriter writer_;
  bool discard_ = false;
  std::size_t discarded_rows_ = 0;
  std::vector<core::CycleRecord> filling_;
  std::vector<core::CycleRecord> pending_;  // handed to the writer thread (guarded by mutex_)
  std::mutex mutex_;
  std::condition_variable changed_;
  bool has_pending_ = false;
  bool stop_ = false;
  std::atomic<bool> failed_{false};  // set under mutex_, read without it by write()
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace bikesim::tools
