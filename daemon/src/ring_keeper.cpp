#include "ring_keeper.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include "bikesim/ipc/ring_status.hpp"

namespace bikesim::daemon {

void keep_ring(ipc::StateRingWriter& ring) {
  static bool failure_logged = false;  // supervisor thread only
  if (!ring.lost()) return;
  const std::uint64_t old_generation = ring.generation();
  if (auto recovered = ring.recover(); !recovered) {
    if (!failure_logged) {
      spdlog::error(
          "state ring {} was truncated by another process; the loop runs on, but readers cannot attach: {}",
          ring.path(), recovered.error().message);
      failure_logged = true;
    }
    return;
  }
  failure_logged = false;
  spdlog::error(
      "state ring {} was truncated by another process; the loop ran on, and a new ring file (generation {} "
      "after {}) replaces it: readers reattach",
      ring.path(), ring.generation(), old_generation);
}

nlohmann::json OwnRingStatus::json() {
  if (reader_) {
    const auto live = reader_->check();
    if (live == ipc::WriterLiveness::kTruncated || live == ipc::WriterLiveness::kRestarted ||
        live == ipc::WriterLiveness::kRemoved) {
      reader_.reset();
    }
  }
  if (!reader_) {
    auto attached = ipc::StateRingReader::attach(path_);
    if (!attached) {
      const auto code = attached.error().code;
      if (code == ipc::ErrorCode::kMissing || code == ipc::ErrorCode::kNotReady)
        return {{"state", "STARTING"}};
      // E.g. someone else's file now sits at the path (§13): say so, never show its contents.
      return {{"state", "UNKNOWN"}, {"ring_error", attached.error().message}};
    }
    if (attached->writer_pid() != static_cast<std::uint64_t>(getpid())) {
      return {{"state", "UNKNOWN"},
              {"ring_error", "state ring " + path_ + " is written by pid " +
                                 std::to_string(attached->writer_pid()) + ", not by this daemon"}};
    }
    reader_.emplace(std::move(attached.value()));
  }
  return ipc::ring_status_json(*reader_);
}

}  // namespace bikesim::daemon
