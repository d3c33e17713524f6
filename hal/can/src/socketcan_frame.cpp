#include "bikesim/can/socketcan_frame.hpp"

namespace bikesim::can {

namespace {
constexpr std::uint32_t kMaxStandardId = CAN_SFF_MASK;  // 0x7FF
constexpr std::uint8_t kMaxDlc = CAN_MAX_DLEN;          // 8
}  // namespace

std::uint8_t wire_dlc(const struct can_frame& frame) {
  if (frame.len == kMaxDlc && frame.len8_dlc > kMaxDlc && frame.len8_dlc <= CAN_MAX_RAW_DLC)
    return frame.len8_dlc;
  return frame.len;
}

RxFrameKind from_kernel_frame(const struct can_frame& in, CanFrame& out) {
  if ((in.can_id & CAN_ERR_FLAG) != 0) return RxFrameKind::kError;
  if ((in.can_id & CAN_EFF_FLAG) != 0) return RxFrameKind::kExtendedId;
  const std::uint8_t dlc = wire_dlc(in);
  if (dlc > kMaxDlc) return RxFrameKind::kInvalidDlc;
  out.id = in.can_id & kMaxStandardId;
  out.dlc = dlc;
  out.rtr = (in.can_id & CAN_RTR_FLAG) != 0;
  out.data = {};
  if (!out.rtr)
    for (std::uint8_t i = 0; i < dlc; ++i) out.data[i] = in.data[i];
  out.timestamp_ns = 0;
  return RxFrameKind::kData;
}

bool to_kernel_frame(const CanFrame& in, struct can_frame& out) {
  if (in.id > kMaxStandardId || in.dlc > kMaxDlc) return false;
  out = {};
  out.can_id = in.id | (in.rtr ? CAN_RTR_FLAG : 0u);
  out.len = in.dlc;
  if (!in.rtr)
    for (std::uint8_t i = 0; i < in.dlc; ++i) out.data[i] = in.data[i];
  return true;
}

}  // namespace bikesim::can
