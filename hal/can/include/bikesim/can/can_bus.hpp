#pragma once
// The frame transport under the CANopen layer. SocketCanBus implements it on a real interface (vcan0, can0);
// tests may implement it in-process. All calls are non-blocking and allocation-free (RT-safe).
#include <cstdint>

#include "bikesim/can/can_frame.hpp"

namespace bikesim::can {

enum class SendResult : std::uint8_t { kSent, kQueueFull, kError };

// Decoded bus condition (from SocketCAN error frames, CAN_ERR_*).
struct BusErrorCounters {
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t error_warning = 0;
  std::uint64_t lost_arbitration = 0;
  std::uint64_t controller_restarted = 0;
  std::uint64_t protocol_violations = 0;
  std::uint64_t tx_queue_full = 0;  // sends refused because the tx queue was full (never waited on)
  std::uint64_t rx_overflow =
      0;  // frames dropped by the kernel socket buffer (SO_RXQ_OVFL) or the controller
  std::uint64_t error_frames = 0;  // every error frame seen
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  // Never blocks: a full queue returns kQueueFull and is counted.
  virtual SendResult send(const CanFrame& frame) = 0;
  // Never blocks: true and fills `out` when a data frame was waiting; error frames are consumed and counted,
  // not returned.
  virtual bool receive(CanFrame& out) = 0;
  [[nodiscard]] virtual const BusErrorCounters& errors() const = 0;
};

}  // namespace bikesim::can
