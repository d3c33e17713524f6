#pragma once
// SDO server over an object dictionary (the emulator's side; also the counterpart of the client's tests).
// Not on an RT path: the dictionary may allocate.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/can_frame.hpp"
#include "bikesim/can/sdo.hpp"

namespace bikesim::can {

enum class OdAccess : std::uint8_t { kRo, kWo, kRw, kConst };

struct OdEntry {
  OdAccess access = OdAccess::kRw;
  std::vector<std::uint8_t> value;  // little-endian; its size is the object's size
  bool variable_size = false;       // strings/domains: any written length is accepted
  // Called before a write is stored; return 0 to accept, else the abort code to answer.
  std::function<std::uint32_t(const std::vector<std::uint8_t>&)> on_write;
  // Called after a write was stored.
  std::function<void(const std::vector<std::uint8_t>&)> after_write;
};

class ObjectDictionary {
 public:
  void add(std::uint16_t index, std::uint8_t sub, OdAccess access, std::vector<std::uint8_t> value,
           bool variable_size = false);
  void add_u8(std::uint16_t index, std::uint8_t sub, OdAccess a, std::uint8_t v) { add(index, sub, a, {v}); }
  void add_u16(std::uint16_t index, std::uint8_t sub, OdAccess a, std::uint16_t v);
  void add_u32(std::uint16_t index, std::uint8_t sub, OdAccess a, std::uint32_t v);
  void add_string(std::uint16_t index, std::uint8_t sub, OdAccess a, const char* s);
  OdEntry* find(std::uint16_t index, std::uint8_t sub);
  [[nodiscard]] bool has_index(std::uint16_t index) const;
  // Reads up to 4 bytes little-endian (0 if absent).
  [[nodiscard]] std::uint32_t get_u32(std::uint16_t index, std::uint8_t sub) const;
  void set_u32(std::uint16_t index, std::uint8_t sub, std::uint32_t v);  // keeps the entry's size

  // Check and store a write coming from the bus: returns 0 or the abort code.
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, const std::vector<std::uint8_t>& bytes);
  // Returns 0 and the bytes, or the abort code.
  std::uint32_t read(std::uint16_t index, std::uint8_t sub, std::vector<std::uint8_t>& out) const;

 private:
  std::map<std::uint32_t, OdEntry> entries_;  // key index << 8 | sub
};

class SdoServer {
 public:
  SdoServer(CanBus& bus, std::uint8_t node_id, ObjectDictionary& od);
  // True if `f` was a request to this server (handled).
  bool on_frame(const CanFrame& f, std::uint64_t now_ns);
  // Drops a segmented transfer whose client went silent (CiA 301: the server aborts it).
  void poll(std::uint64_t now_ns);
  void set_timeout_ns(std::uint64_t t) { timeout_ns_ = t; }
  // Fault injection: answer the next request touching `index` (0xFFFF = any) with abort `code`.
  void inject_abort(std::uint16_t index, std::uint32_t code) { injected_ = Injected{index, code}; }
  // While true, requests are ignored (a server that does not answer: the client times out).
  void set_silent(bool s) { silent_ = s; }
  [[nodiscard]] std::uint64_t aborts_sent() const { return aborts_sent_; }
  [[nodiscard]] std::uint64_t requests() const { return requests_; }
  [[nodiscard]] std::uint32_t last_abort_code() const { return last_abort_; }

 private:
  void send_abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code);
  void reply(const CanFrame& f);
  // One per client command specifier; `r` is the response frame with the multiplexer already copied.
  void on_initiate_download(const CanFrame& f, CanFrame& r);
  void on_download_segment(const CanFrame& f, CanFrame& r);
  void on_initiate_upload(CanFrame& r);
  void on_upload_segment(const CanFrame& f, CanFrame& r);
  enum class Phase : std::uint8_t { kNone, kDownload, kUpload };
  // False (and an abort sent) unless a transfer of `phase` is open and the toggle bit is this segment's.
  [[nodiscard]] bool segment_request_ok(Phase phase, const CanFrame& f);
  CanBus& bus_;
  std::uint8_t node_;
  ObjectDictionary& od_;
  Phase phase_ = Phase::kNone;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  std::vector<std::uint8_t> buf_;
  std::size_t expected_ = 0;
  std::size_t offset_ = 0;
  std::uint8_t toggle_ = 0;
  std::uint64_t timeout_ns_ = 1'000'000'000;
  std::uint64_t deadline_ns_ = 0;
  struct Injected {
    std::uint16_t index;
    std::uint32_t code;
  };
  std::optional<Injected> injected_;
  bool silent_ = false;
  std::uint64_t aborts_sent_ = 0;
  std::uint64_t requests_ = 0;
  std::uint32_t last_abort_ = 0;
};

}  // namespace bikesim::can
