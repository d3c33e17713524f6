#pragma once
// EMCY (CiA 301 7.2.7): error code, error register and 5 manufacturer bytes; decoding into names (CiA 301
// table 21, CiA 402 additions for the drive).
#include <array>
#include <cstddef>
#include <cstdint>

#include "bikesim/can/can_frame.hpp"

namespace bikesim::can {

struct EmcyMessage {
  std::uint8_t node_id = 0;
  std::uint16_t error_code = 0;     // 0x0000 = error reset / no error
  std::uint8_t error_register = 0;  // object 0x1001
  std::array<std::uint8_t, 5> manufacturer{};
};

// False (and nothing written) unless `f` is an 8-byte EMCY of a node (0x081..0x0FF, not RTR).
bool decode_emcy(const CanFrame& f, EmcyMessage& out);
CanFrame encode_emcy(const EmcyMessage& m);

// Name of the most specific known class of the code: exact, else xxx0, else xx00, else x000 ("Generic error"
// ...).
const char* emcy_error_code_name(std::uint16_t code);
// Names of the set bits of the error register joined by ", " into `buf` (never overflows; "no error" for 0).
const char* emcy_error_register_names(std::uint8_t reg, char* buf, std::size_t size);

}  // namespace bikesim::can
