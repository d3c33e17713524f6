#include "bikesim/can/drive/sdo_server.hpp"

#include <cstring>

#include "bikesim/can/canopen_ids.hpp"
#include "bikesim/can/sdo_abort.hpp"

namespace bikesim::can {

namespace {
constexpr std::uint32_t key(std::uint16_t index, std::uint8_t sub) {
  return (std::uint32_t{index} << 8) | sub;
}
}  // namespace

void ObjectDictionary::add(std::uint16_t index, std::uint8_t sub, OdAccess access,
                           std::vector<std::uint8_t> value, bool variable_size) {
  OdEntry e;
  e.access = access;
  e.value = std::move(value);
  e.variable_size = variable_size;
  entries_[key(index, sub)] = std::move(e);
}

void ObjectDictionary::add_u16(std::uint16_t index, std::uint8_t sub, OdAccess a, std::uint16_t v) {
  add(index, sub, a, {static_cast<std::uint8_t>(v & 0xFF), static_cast<std::uint8_t>(v >> 8)});
}

void ObjectDictionary::add_u32(std::uint16_t index, std::uint8_t sub, OdAccess a, std::uint32_t v) {
  add(index, sub, a,
      {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v >> 16),
       static_cast<std::uint8_t>(v >> 24)});
}

void ObjectDictionary::add_string(std::uint16_t index, std::uint8_t sub, OdAccess a, const char* s) {
  add(index, sub, a, std::vector<std::uint8_t>(s, s + std::strlen(s)), true);
}

OdEntry* ObjectDictionary::find(std::uint16_t index, std::uint8_t sub) {
  auto it = entries_.find(key(index, sub));
  return it == entries_.end() ? nullptr : &it->second;
}

bool ObjectDictionary::has_index(std::uint16_t index) const {
  auto it = entries_.lower_bound(key(index, 0));
  return it != entries_.end() && (it->first >> 8) == index;
}

std::uint32_t ObjectDictionary::get_u32(std::uint16_t index, std::uint8_t sub) const {
  auto it = entries_.find(key(index, sub));
  if (it == entries_.end()) return 0;
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < it->second.value.size() && i < 4; ++i)
    v |= std::uint32_t{it->second.value[i]} << (8 * i);
  return v;
}

void ObjectDictionary::set_u32(std::uint16_t index, std::uint8_t sub, std::uint32_t v) {
  OdEntry* e = find(index, sub);
  if (!e) return;
  for (std::size_t i = 0; i < e->value.size() && i < 4; ++i)
    e->value[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint32_t ObjectDictionary::write(std::uint16_t index, std::uint8_t sub,
                                      const std::vector<std::uint8_t>& bytes) {
  OdEntry* e = find(index, sub);
  if (!e) return has_index(index) ? kSdoAbortNoSubIndex : kSdoAbortNoObject;
  if (e->access == OdAccess::kRo || e->access == OdAccess::kConst) return kSdoAbortReadOnly;
  if (!e->variable_size && bytes.size() != e->value.size()) {
    return bytes.size() > e->value.size() ? kSdoAbortLengthTooHigh : kSdoAbortLengthTooLow;
  }
  if (e->on_write) {
    if (const std::uint32_t code = e->on_write(bytes)) return code;
  }
  e->value = bytes;
  if (e->after_write) e->after_write(e->value);
  return 0;
}

std::uint32_t ObjectDictionary::read(std::uint16_t index, std::uint8_t sub,
                                     std::vector<std::uint8_t>& out) const {
  auto it = entries_.find(key(index, sub));
  if (it == entries_.end()) return has_index(index) ? kSdoAbortNoSubIndex : kSdoAbortNoObject;
  if (it->second.access == OdAccess::kWo) return kSdoAbortWriteOnly;
  out = it->second.value;
  return 0;
}

SdoServer::SdoServer(CanBus& bus, std::uint8_t node_id, ObjectDictionary& od)
    : bus_(bus), node_(node_id), od_(od) {}

void SdoServer::reply(const CanFrame& f) { bus_.send(f); }

void SdoServer::send_abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  ++aborts_sent_;
  last_abort_ = code;
  phase_ = Phase::kNone;
  reply(sdo::make_abort(sdo_tx_cob(node_), index, sub, code));
}

void SdoServer::poll(std::uint64_t now_ns) {
  if (phase_ != Phase::kNone && now_ns >= deadline_ns_) send_abort(index_, sub_, kSdoAbortTimeout);
}

bool SdoServer::on_frame(const CanFrame& f, std::uint64_t now_ns) {
  if (f.id != sdo_rx_cob(node_) || f.rtr) return false;
  if (silent_) return true;
  ++requests_;
  if (f.dlc != 8) {
    send_abort(index_, sub_, kSdoAbortCommandSpecifier);
    return true;
  }
  const std::uint8_t cs = sdo::command_specifier(f);
  if (cs == sdo::kCsAbort) {  // the client gave up
    phase_ = Phase::kNone;
    return true;
  }
  deadline_ns_ = now_ns + timeout_ns_;
  CanFrame r;
  r.id = sdo_tx_cob(node_);
  r.dlc = 8;
  if (cs == sdo::kCcsInitiateDownload || cs == sdo::kCcsInitiateUpload) {
    index_ = sdo::frame_index(f);
    sub_ = sdo::frame_sub(f);
    if (injected_ && (injected_->index == 0xFFFF || injected_->index == index_)) {
      const std::uint32_t code = injected_->code;
      injected_.reset();
      send_abort(index_, sub_, code);
      return true;
    }
    r.data[1] = f.data[1];
    r.data[2] = f.data[2];
    r.data[3] = f.data[3];
  }
  switch (cs) {
    case sdo::kCcsInitiateDownload: on_initiate_download(f, r); break;
    case sdo::kCcsDownloadSegment: on_download_segment(f, r); break;
    case sdo::kCcsInitiateUpload: on_initiate_upload(r); break;
    case sdo::kCcsUploadSegment: on_upload_segment(f, r); break;
    default: send_abort(index_, sub_, kSdoAbortCommandSpecifier); break;
  }
  return true;
}

// Initiate download (CiA 301 7.2.4.3.3): expedited writes at once; segmented ones start a transfer.
void SdoServer::on_initiate_download(const CanFrame& f, CanFrame& r) {
  const bool expedited = f.data[0] & 0x02;
  const bool size_indicated = f.data[0] & 0x01;
  if (expedited) {
    const std::size_t n = size_indicated ? 4 - ((f.data[0] >> 2) & 0x03) : 4;
    std::vector<std::uint8_t> bytes(f.data.begin() + 4, f.data.begin() + 4 + static_cast<long>(n));
    if (const std::uint32_t code = od_.write(index_, sub_, bytes)) {
      send_abort(index_, sub_, code);
      return;
    }
    phase_ = Phase::kNone;
  } else {
    expected_ = size_indicated ? sdo::frame_u32(f) : 0;
    if (expected_ > kSdoMaxBytes) {
      send_abort(index_, sub_, kSdoAbortOutOfMemory);
      return;
    }
    if (!od_.find(index_, sub_)) {
      send_abort(index_, sub_, od_.has_index(index_) ? kSdoAbortNoSubIndex : kSdoAbortNoObject);
      return;
    }
    buf_.clear();
    toggle_ = 0;
    phase_ = Phase::kDownload;
  }
  r.data[0] = 0x60;
  reply(r);
}

bool SdoServer::segment_request_ok(Phase phase, const CanFrame& f) {
  if (phase_ != phase) {
    send_abort(index_, sub_, kSdoAbortCommandSpecifier);
    return false;
  }
  if (((f.data[0] >> 4) & 1u) != toggle_) {
    send_abort(index_, sub_, kSdoAbortToggleBit);
    return false;
  }
  return true;
}

// Download segment (7.2.4.3.5): toggle bit, bounded buffer, the write on the last segment.
void SdoServer::on_download_segment(const CanFrame& f, CanFrame& r) {
  if (!segment_request_ok(Phase::kDownload, f)) return;
  const std::size_t n = 7 - ((f.data[0] >> 1) & 0x07);
  buf_.insert(buf_.end(), f.data.begin() + 1, f.data.begin() + 1 + static_cast<long>(n));
  if (buf_.size() > kSdoMaxBytes) {
    send_abort(index_, sub_, kSdoAbortOutOfMemory);
    return;
  }
  r.data[0] = static_cast<std::uint8_t>(0x20 | (toggle_ << 4));
  toggle_ ^= 1u;
  if (f.data[0] & 0x01) {  // last segment
    if (expected_ && buf_.size() != expected_) {
      send_abort(index_, sub_, kSdoAbortLengthMismatch);
      return;
    }
    if (const std::uint32_t code = od_.write(index_, sub_, buf_)) {
      send_abort(index_, sub_, code);
      return;
    }
    phase_ = Phase::kNone;
  }
  reply(r);
}

// Initiate upload (7.2.4.3.6): up to 4 bytes expedited, more segmented.
void SdoServer::on_initiate_upload(CanFrame& r) {
  std::vector<std::uint8_t> bytes;
  if (const std::uint32_t code = od_.read(index_, sub_, bytes)) {
    send_abort(index_, sub_, code);
    return;
  }
  if (bytes.size() <= 4 && !bytes.empty()) {
    r.data[0] = static_cast<std::uint8_t>(0x40 | ((4 - bytes.size()) << 2) | 0x03);
    std::memcpy(&r.data[4], bytes.data(), bytes.size());
    phase_ = Phase::kNone;
  } else {
    r.data[0] = 0x41;
    for (int i = 0; i < 4; ++i) r.data[4 + i] = static_cast<std::uint8_t>(bytes.size() >> (8 * i));
    buf_ = std::move(bytes);
    offset_ = 0;
    toggle_ = 0;
    phase_ = Phase::kUpload;
  }
  reply(r);
}

// Upload segment (7.2.4.3.8).
void SdoServer::on_upload_segment(const CanFrame& f, CanFrame& r) {
  if (!segment_request_ok(Phase::kUpload, f)) return;
  const std::size_t left = buf_.size() - offset_;
  const std::size_t n = left > 7 ? 7 : left;
  const bool last = offset_ + n == buf_.size();
  r.data[0] = static_cast<std::uint8_t>((toggle_ << 4) | ((7 - n) << 1) | (last ? 1 : 0));
  std::memcpy(&r.data[1], buf_.data() + offset_, n);
  offset_ += n;
  toggle_ ^= 1u;
  if (last) phase_ = Phase::kNone;
  reply(r);
}

}  // namespace bikesim::can
