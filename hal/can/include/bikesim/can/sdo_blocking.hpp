#pragma once
// Blocking SDO helpers for boot and tools (never the RT path): run the non-blocking client until it finishes,
// handing every other received frame to `other` (heartbeats, EMCY, boot-ups arriving meanwhile).
#include <cstddef>
#include <cstdint>

#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/clock.hpp"
#include "bikesim/can/sdo_client.hpp"

namespace bikesim::can {

class FrameListener {
 public:
  virtual ~FrameListener() = default;
  virtual void on_frame(const CanFrame& f, std::uint64_t now_ns) = 0;
};

struct SdoBlockingOptions {
  std::uint64_t timeout_ns = 100'000'000;  // per server response
  std::uint64_t poll_interval_ns = 50'000;
  bool force_segmented = false;
  FrameListener* other = nullptr;
};

SdoStatus sdo_download_blocking(SdoClient& client, CanBus& bus, Clock& clock, std::uint16_t index,
                                std::uint8_t sub, const std::uint8_t* data, std::size_t size,
                                const SdoBlockingOptions& opt = {});
SdoStatus sdo_upload_blocking(SdoClient& client, CanBus& bus, Clock& clock, std::uint16_t index,
                              std::uint8_t sub, const SdoBlockingOptions& opt = {});
// Little-endian write of the low `size` (1, 2 or 4) bytes of `value`.
SdoStatus sdo_write_blocking(SdoClient& client, CanBus& bus, Clock& clock, std::uint16_t index,
                             std::uint8_t sub, std::uint32_t value, std::size_t size,
                             const SdoBlockingOptions& opt = {});

}  // namespace bikesim::can
