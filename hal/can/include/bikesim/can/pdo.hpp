#pragma once
// PDO mapping (CiA 301 7.4.7): up to 8 objects packed little-endian, bit by bit, into at most 64 bits.
// Encode/decode are allocation-free.
#include <array>
#include <cstdint>

#include "bikesim/can/can_frame.hpp"

namespace bikesim::can {

struct PdoEntry {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t bits = 0;   // 1..32
  bool is_signed = false;  // sign-extend on decode
  // The value written into the mapping object 0x16xx/0x1Axx: index << 16 | sub << 8 | bits.
  [[nodiscard]] constexpr std::uint32_t mapping_value() const {
    return (std::uint32_t{index} << 16) | (std::uint32_t{sub} << 8) | bits;
  }
};

struct PdoMapping {
  std::array<PdoEntry, 8> entries{};
  std::uint8_t count = 0;
  [[nodiscard]] unsigned total_bits() const;
  [[nodiscard]] std::uint8_t dlc() const { return static_cast<std::uint8_t>((total_bits() + 7) / 8); }
  // Valid: 1..8 entries, each 1..32 bits, at most 64 bits in all.
  [[nodiscard]] bool valid() const;
  bool add(PdoEntry e);
};

PdoEntry pdo_entry_from_mapping_value(std::uint32_t v, bool is_signed = false);

// Packs values[0..count) (truncated to each entry's width) into frame.data; sets dlc. False if the mapping is
// invalid.
bool pdo_encode(const PdoMapping& m, const std::int64_t* values, CanFrame& frame);
// Unpacks; false (nothing written) unless frame.dlc equals the mapping's dlc and the frame is not RTR.
bool pdo_decode(const PdoMapping& m, const CanFrame& frame, std::int64_t* values);

}  // namespace bikesim::can
