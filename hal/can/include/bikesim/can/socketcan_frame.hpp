#pragma once
// Conversion between the kernel's struct can_frame and CanFrame, with the validation docs/design.md §6 asks
// for
// ("frames are validated before use"). Pure functions: testable on any host.
#include <linux/can.h>

#include <cstdint>

#include "bikesim/can/can_frame.hpp"

namespace bikesim::can {

enum class RxFrameKind : std::uint8_t {
  kData,        // a classic 11-bit data or remote frame, `out` filled
  kError,       // an error frame (CAN_ERR_FLAG): decode with decode_error_frame
  kInvalidDlc,  // DLC above 8 (raw DLC 9..15 in len8_dlc, or len > 8): dropped and counted
  kExtendedId,  // a 29-bit frame: this project uses 11-bit CANopen ids only; dropped and counted
};

// The DLC as sent on the wire: len, or len8_dlc (9..15) when the controller reports one for an 8-byte
// payload.
[[nodiscard]] std::uint8_t wire_dlc(const struct can_frame& frame);

// Classifies a received frame and, for kData, converts it (timestamp_ns left 0 for the caller).
[[nodiscard]] RxFrameKind from_kernel_frame(const struct can_frame& in, CanFrame& out);

// False (and `out` untouched) when `in` cannot be sent: id above 0x7FF or dlc above 8.
[[nodiscard]] bool to_kernel_frame(const CanFrame& in, struct can_frame& out);

}  // namespace bikesim::can
