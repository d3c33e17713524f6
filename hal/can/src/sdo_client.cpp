#include "bikesim/can/sdo_client.hpp"

#include <cstring>

#include "bikesim/can/canopen_ids.hpp"
#include "bikesim/can/sdo_abort.hpp"

namespace bikesim::can {

namespace sdo {
CanFrame make_abort(std::uint32_t cob, std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  CanFrame f;
  f.id = cob;
  f.dlc = 8;
  f.data[0] = 0x80;
  f.data[1] = static_cast<std::uint8_t>(index & 0xFF);
  f.data[2] = static_cast<std::uint8_t>(index >> 8);
  f.data[3] = sub;
  for (int i = 0; i < 4; ++i) f.data[4 + i] = static_cast<std::uint8_t>(code >> (8 * i));
  return f;
}
}  // namespace sdo

const char* sdo_status_name(SdoStatus s) {
  switch (s) {
    case SdoStatus::kIdle: return "idle";
    case SdoStatus::kBusy: return "busy";
    case SdoStatus::kDone: return "done";
    case SdoStatus::kAborted: return "aborted by the server";
    case SdoStatus::kTimedOut: return "timed out";
    case SdoStatus::kLocalError: return "local error";
  }
  return "invalid";
}

SdoClient::SdoClient(CanBus& bus, std::uint8_t server_node_id) : bus_(bus), node_(server_node_id) {}

bool SdoClient::send(const CanFrame& f) { return bus_.send(f) == SendResult::kSent; }

void SdoClient::local_abort(std::uint32_t code, SdoStatus s) {
  abort_code_ = code;
  send(sdo::make_abort(sdo_rx_cob(node_), index_, sub_, code));
  finish(s);
}

void SdoClient::abort(std::uint32_t code) {
  if (busy()) local_abort(code, SdoStatus::kLocalError);
}

namespace {
CanFrame request_frame(std::uint8_t node, std::uint8_t byte0, std::uint16_t index, std::uint8_t sub) {
  CanFrame f;
  f.id = sdo_rx_cob(node);
  f.dlc = 8;
  f.data[0] = byte0;
  f.data[1] = static_cast<std::uint8_t>(index & 0xFF);
  f.data[2] = static_cast<std::uint8_t>(index >> 8);
  f.data[3] = sub;
  return f;
}
}  // namespace

bool SdoClient::start_download(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                               std::size_t size, std::uint64_t now_ns, std::uint64_t timeout_ns,
                               bool force_segmented) {
  if (busy()) return false;
  index_ = index;
  sub_ = sub;
  abort_code_ = 0;
  segments_ = 0;
  if (size == 0 || size > kSdoMaxBytes || data == nullptr) {
    finish(SdoStatus::kLocalError);
    return false;
  }
  std::memcpy(buf_.data(), data, size);
  size_ = size;
  offset_ = 0;
  toggle_ = 0;
  timeout_ns_ = timeout_ns;
  deadline_ns_ = now_ns + timeout_ns;
  CanFrame f;
  if (size <= 4 && !force_segmented) {
    // Expedited: ccs=1, n = 4 - size unused bytes, e=1, s=1.
    f = request_frame(node_, static_cast<std::uint8_t>(0x20 | ((4 - size) << 2) | 0x03), index, sub);
    std::memcpy(&f.data[4], data, size);
    offset_ = size;
  } else {
    // Segmented: ccs=1, e=0, s=1, size in bytes 4..7.
    f = request_frame(node_, 0x21, index, sub);
    for (int i = 0; i < 4; ++i) f.data[4 + i] = static_cast<std::uint8_t>(size >> (8 * i));
  }
  phase_ = Phase::kInitDownload;
  status_ = SdoStatus::kBusy;
  if (!send(f)) {
    finish(SdoStatus::kLocalError);
    return false;
  }
  return true;
}

bool SdoClient::start_upload(std::uint16_t index, std::uint8_t sub, std::uint64_t now_ns,
                             std::uint64_t timeout_ns) {
  if (busy()) return false;
  index_ = index;
  sub_ = sub;
  abort_code_ = 0;
  segments_ = 0;
  size_ = 0;
  expected_ = 0;
  toggle_ = 0;
  timeout_ns_ = timeout_ns;
  deadline_ns_ = now_ns + timeout_ns;
  phase_ = Phase::kInitUpload;
  status_ = SdoStatus::kBusy;
  if (!send(request_frame(node_, 0x40, index, sub))) {
    finish(SdoStatus::kLocalError);
    return false;
  }
  return true;
}

void SdoClient::send_download_segment() {
  const std::size_t left = size_ - offset_;
  const std::size_t n = left > 7 ? 7 : left;
  const bool last = offset_ + n == size_;
  CanFrame f;
  f.id = sdo_rx_cob(node_);
  f.dlc = 8;
  f.data[0] = static_cast<std::uint8_t>((toggle_ << 4) | ((7 - n) << 1) | (last ? 1 : 0));
  std::memcpy(&f.data[1], buf_.data() + offset_, n);
  offset_ += n;
  ++segments_;
  phase_ = Phase::kDownloadSegment;
  if (!send(f)) finish(SdoStatus::kLocalError);
}

void SdoClient::send_upload_segment_request() {
  CanFrame f;
  f.id = sdo_rx_cob(node_);
  f.dlc = 8;
  f.data[0] = static_cast<std::uint8_t>(0x60 | (toggle_ << 4));
  phase_ = Phase::kUploadSegment;
  if (!send(f)) finish(SdoStatus::kLocalError);
}

bool SdoClient::on_frame(const CanFrame& f, std::uint64_t now_ns) {
  if (f.id != sdo_tx_cob(node_) || f.rtr) return false;
  if (!busy()) return true;  // a late or stray answer: consumed, ignored
  if (f.dlc != 8) {
    local_abort(kSdoAbortCommandSpecifier, SdoStatus::kLocalError);
    return true;
  }
  const std::uint8_t cs = sdo::command_specifier(f);
  if (cs == sdo::kCsAbort) {
    abort_code_ = sdo::frame_u32(f);
    finish(SdoStatus::kAborted);
    return true;
  }
  deadline_ns_ = now_ns + timeout_ns_;
  const bool initiate = phase_ == Phase::kInitDownload || phase_ == Phase::kInitUpload;
  if (initiate && (sdo::frame_index(f) != index_ || sdo::frame_sub(f) != sub_)) {
    local_abort(kSdoAbortGeneral, SdoStatus::kLocalError);  // answer to another object: protocol error
    return true;
  }
  switch (phase_) {
    case Phase::kInitDownload:
      if (cs != sdo::kScsInitiateDownload) {
        local_abort(kSdoAbortCommandSpecifier, SdoStatus::kLocalError);
      } else if (offset_ == size_) {
        finish(SdoStatus::kDone);  // expedited
      } else {
        send_download_segment();
      }
      break;
    case Phase::kDownloadSegment: on_download_segment_answer(cs, f); break;
    case Phase::kInitUpload: on_initiate_upload_answer(cs, f); break;
    case Phase::kUploadSegment: on_upload_segment_answer(cs, f); break;
    case Phase::kNone: break;
  }
  return true;
}

bool SdoClient::segment_answer_ok(std::uint8_t cs, std::uint8_t expected_cs, const CanFrame& f) {
  if (cs != expected_cs) {
    local_abort(kSdoAbortCommandSpecifier, SdoStatus::kLocalError);
    return false;
  }
  if (((f.data[0] >> 4) & 1u) != toggle_) {
    local_abort(kSdoAbortToggleBit, SdoStatus::kLocalError);
    return false;
  }
  return true;
}

// Download segment confirmed (CiA 301 7.2.4.3.5): the next segment, or done.
void SdoClient::on_download_segment_answer(std::uint8_t cs, const CanFrame& f) {
  if (!segment_answer_ok(cs, sdo::kScsDownloadSegment, f)) return;
  toggle_ ^= 1u;
  if (offset_ == size_) {
    finish(SdoStatus::kDone);
  } else {
    send_download_segment();
  }
}

// Initiate upload answered (7.2.4.3.6): expedited data, or the size of a segmented transfer.
void SdoClient::on_initiate_upload_answer(std::uint8_t cs, const CanFrame& f) {
  if (cs != sdo::kScsInitiateUpload) {
    local_abort(kSdoAbortCommandSpecifier, SdoStatus::kLocalError);
    return;
  }
  const bool expedited = f.data[0] & 0x02;
  const bool size_indicated = f.data[0] & 0x01;
  if (expedited) {
    const std::size_t n = size_indicated ? 4 - ((f.data[0] >> 2) & 0x03) : 4;
    std::memcpy(buf_.data(), &f.data[4], n);
    size_ = n;
    finish(SdoStatus::kDone);
  } else {
    expected_ = size_indicated ? sdo::frame_u32(f) : 0;
    if (expected_ > kSdoMaxBytes) {
      local_abort(kSdoAbortOutOfMemory, SdoStatus::kLocalError);
      return;
    }
    send_upload_segment_request();
  }
}

// Upload segment received (7.2.4.3.8): bounded by kSdoMaxBytes and by the announced size.
void SdoClient::on_upload_segment_answer(std::uint8_t cs, const CanFrame& f) {
  if (!segment_answer_ok(cs, sdo::kScsUploadSegment, f)) return;
  const std::size_t n = 7 - ((f.data[0] >> 1) & 0x07);
  const bool last = f.data[0] & 0x01;
  if (size_ + n > kSdoMaxBytes || (expected_ && size_ + n > expected_)) {
    local_abort(kSdoAbortLengthTooHigh, SdoStatus::kLocalError);
    return;
  }
  std::memcpy(buf_.data() + size_, &f.data[1], n);
  size_ += n;
  ++segments_;
  toggle_ ^= 1u;
  if (last) {
    if (expected_ && size_ != expected_) {
      local_abort(kSdoAbortLengthTooLow, SdoStatus::kLocalError);
    } else {
      finish(SdoStatus::kDone);
    }
  } else {
    send_upload_segment_request();
  }
}

SdoStatus SdoClient::poll(std::uint64_t now_ns) {
  if (busy() && now_ns >= deadline_ns_) local_abort(kSdoAbortTimeout, SdoStatus::kTimedOut);
  return status_;
}

std::uint32_t SdoClient::value_u32() const {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < size_ && i < 4; ++i) v |= std::uint32_t{buf_[i]} << (8 * i);
  return v;
}

}  // namespace bikesim::can
