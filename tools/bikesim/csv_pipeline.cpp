#include "csv_pipeline.hpp"

#include <utility>

namespace bikesim::tools {

CsvPipeline::CsvPipeline(ipc::CsvRecordWriter writer) : writer_(std::move(writer)) {
  // A discarding writer formats nothing: no thread, just the count (the --no-csv baseline stays the loop
  // alone).
  discard_ = writer_.discards();
  if (!discard_) {
    filling_.reserve(kBatchRecords);
    pending_.reserve(kBatchRecords);
    thread_ = std::thread([this] { run(); });
  }
}

CsvPipeline::~CsvPipeline() { (void)finish(); }

bool CsvPipeline::write(const core::CycleRecord& record) {
  if (discard_) {
    ++discarded_rows_;
    return true;
  }
  filling_.push_back(record);
  if (filling_.size() == kBatchRecords) hand_over();
  return !failed_.load(std::memory_order_relaxed);
}

// Waits until the writer thread has taken the previous batch, then gives it this one.
void CsvPipeline::hand_over() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return !has_pending_ || failed_; });
  if (failed_) {
    filling_.clear();
    return;
  }
  std::swap(filling_, pending_);
  has_pending_ = true;
  changed_.notify_all();
}

void CsvPipeline::run() {
  std::vector<core::CycleRecord> batch;
  batch.reserve(kBatchRecords);
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return has_pending_ || stop_; });
      if (!has_pending_) return;  // stop_ and nothing left
      std::swap(batch, pending_);
      has_pending_ = false;
      changed_.notify_all();
    }
    bool ok = true;
    for (const core::CycleRecord& r : batch) {
      if (!writer_.write(r)) {
        ok = false;
        break;
      }
    }
    batch.clear();
    if (!ok) {
      const std::lock_guard lock(mutex_);
      failed_ = true;
      changed_.notify_all();
      return;
    }
  }
}

ipc::Result<void> CsvPipeline::finish() {
  if (finished_) return {};
  finished_ = true;
  if (!discard_) {
    if (!filling_.empty()) hand_over();
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
      changed_.notify_all();
    }
    thread_.join();
  }
  return writer_.close();
}

std::size_t CsvPipeline::rows() const { return discard_ ? discarded_rows_ : writer_.rows(); }

}  // namespace bikesim::tools
