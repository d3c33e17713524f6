#pragma once
// SDO client: one transfer at a time, non-blocking (start_*, then feed frames with on_frame() and call
// poll(now)), allocation-free. sdo_blocking.hpp builds the blocking helpers used at boot on top of it.
#include <array>
#include <cstddef>
#include <cstdint>

#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/can_frame.hpp"
#include "bikesim/can/sdo.hpp"

namespace bikesim::can {

enum class SdoStatus : std::uint8_t {
  kIdle,        // nothing started
  kBusy,        // waiting for the server
  kDone,        // finished; for an upload data() holds the value
  kAborted,     // the server answered with an abort (abort_code())
  kTimedOut,    // no answer within the timeout; the client sent abort 0x05040000 to the server
  kLocalError,  // refused locally (too long, send failed, protocol error of the server -> abort sent)
};

const char* sdo_status_name(SdoStatus s);

class SdoClient {
 public:
  SdoClient(CanBus& bus, std::uint8_t server_node_id);

  // The timeout applies to each server response (a segmented transfer restarts it on every segment).
  // False if busy or the size is 0 or above kSdoMaxBytes (status kLocalError then unless busy).
  bool start_download(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data, std::size_t size,
                      std::uint64_t now_ns, std::uint64_t timeout_ns, bool force_segmented = false);
  bool start_upload(std::uint16_t index, std::uint8_t sub, std::uint64_t now_ns, std::uint64_t timeout_ns);

  // True if the frame was this server's SDO response (consumed), whether or not a transfer was running.
  bool on_frame(const CanFrame& f, std::uint64_t now_ns);
  // Checks the timeout. Returns status().
  SdoStatus poll(std::uint64_t now_ns);
  // Local cancellation: sends an abort with `code` when busy.
  void abort(std::uint32_t code);

  [[nodiscard]] SdoStatus status() const { return status_; }
  [[nodiscard]] bool busy() const { return status_ == SdoStatus::kBusy; }
  [[nodiscard]] std::uint32_t abort_code() const { return abort_code_; }
  [[nodiscard]] const std::uint8_t* data() const { return buf_.data(); }
  [[nodiscard]] std::size_t size() const { return size_; }
  // Little-endian value of the uploaded bytes (up to 4).
  [[nodiscard]] std::uint32_t value_u32() const;
  [[nodiscard]] std::uint16_t index() const { return index_; }
  [[nodiscard]] std::uint8_t sub() const { return sub_; }
  [[nodiscard]] std::uint8_t node_id() const { return node_; }
  [[nodiscard]] std::uint64_t segments() const { return segments_; }  // segments of the current/last transfer

 private:
  enum class Phase : std::uint8_t { kNone, kInitDownload, kDownloadSegment, kInitUpload, kUploadSegment };
  void finish(SdoStatus s) {
    status_ = s;
    phase_ = Phase::kNone;
  }
  void local_abort(std::uint32_t code, SdoStatus s);
  // The server's answer in each transfer phase (on_frame checked the frame and the multiplexer).
  void on_download_segment_answer(std::uint8_t cs, const CanFrame& f);
  void on_initiate_upload_answer(std::uint8_t cs, const CanFrame& f);
  void on_upload_segment_answer(std::uint8_t cs, const CanFrame& f);
  // False (and the transfer aborted) unless `cs` is `expected_cs` and the toggle bit is this segment's.
  [[nodiscard]] bool segment_answer_ok(std::uint8_t cs, std::uint8_t expected_cs, const CanFrame& f);
  bool send(const CanFrame& f);
  void send_download_segment();
  void send_upload_segment_request();

  CanBus& bus_;
  std::uint8_t node_;
  SdoStatus status_ = SdoStatus::kIdle;
  Phase phase_ = Phase::kNone;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  std::uint32_t abort_code_ = 0;
  std::array<std::uint8_t, kSdoMaxBytes> buf_{};
  std::size_t size_ = 0;      // bytes to send (download) or received (upload)
  std::size_t expected_ = 0;  // upload: indicated size (0 = not indicated)
  std::size_t offset_ = 0;    // download: bytes sent
  std::uint8_t toggle_ = 0;
  std::uint64_t timeout_ns_ = 0;
  std::uint64_t deadline_ns_ = 0;
  std::uint64_t segments_ = 0;
};

}  // namespace bikesim::can
