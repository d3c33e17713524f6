#pragma once
// A classic CAN 2.0 frame as the CANopen layer sees it (11-bit ids; DLC 0..8), independent of SocketCAN.
#include <array>
#include <cstdint>

namespace bikesim::can {

struct CanFrame {
  std::uint32_t id = 0;  // 11-bit identifier (COB-ID)
  std::uint8_t dlc = 0;  // 0..8
  bool rtr = false;      // remote transmission request
  std::array<std::uint8_t, 8> data{};
  std::uint64_t timestamp_ns =
      0;  // receive time (kernel/hardware stamp where available, else CLOCK_MONOTONIC at read)
};

}  // namespace bikesim::can
