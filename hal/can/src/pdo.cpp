#include "bikesim/can/pdo.hpp"

namespace bikesim::can {

unsigned PdoMapping::total_bits() const {
  unsigned bits = 0;
  for (std::uint8_t i = 0; i < count && i < entries.size(); ++i) bits += entries[i].bits;
  return bits;
}

bool PdoMapping::valid() const {
  if (count == 0 || count > entries.size()) return false;
  for (std::uint8_t i = 0; i < count; ++i) {
    if (entries[i].bits == 0 || entries[i].bits > 32) return false;
  }
  return total_bits() <= 64;
}

bool PdoMapping::add(PdoEntry e) {
  if (count >= entries.size()) return false;
  entries[count++] = e;
  return true;
}

PdoEntry pdo_entry_from_mapping_value(std::uint32_t v, bool is_signed) {
  PdoEntry e;
  e.index = static_cast<std::uint16_t>(v >> 16);
  e.sub = static_cast<std::uint8_t>((v >> 8) & 0xFF);
  e.bits = static_cast<std::uint8_t>(v & 0xFF);
  e.is_signed = is_signed;
  return e;
}

bool pdo_encode(const PdoMapping& m, const std::int64_t* values, CanFrame& frame) {
  if (!m.valid()) return false;
  std::uint64_t word = 0;
  unsigned pos = 0;
  for (std::uint8_t i = 0; i < m.count; ++i) {
    const unsigned bits = m.entries[i].bits;
    const std::uint64_t mask = (bits == 64) ? ~0ull : ((1ull << bits) - 1);
    word |= (static_cast<std::uint64_t>(values[i]) & mask) << pos;
    pos += bits;
  }
  frame.dlc = m.dlc();
  frame.rtr = false;
  frame.data = {};
  for (unsigned b = 0; b < frame.dlc; ++b) frame.data[b] = static_cast<std::uint8_t>(word >> (8 * b));
  return true;
}

bool pdo_decode(const PdoMapping& m, const CanFrame& frame, std::int64_t* values) {
  if (!m.valid() || frame.rtr || frame.dlc != m.dlc()) return false;
  std::uint64_t word = 0;
  for (unsigned b = 0; b < frame.dlc; ++b) word |= std::uint64_t{frame.data[b]} << (8 * b);
  unsigned pos = 0;
  for (std::uint8_t i = 0; i < m.count; ++i) {
    const unsigned bits = m.entries[i].bits;
    const std::uint64_t mask = (1ull << bits) - 1;
    std::uint64_t raw = (word >> pos) & mask;
    if (m.entries[i].is_signed && (raw >> (bits - 1)) & 1u) raw |= ~mask;  // sign-extend
    values[i] = static_cast<std::int64_t>(raw);
    pos += bits;
  }
  return true;
}

}  // namespace bikesim::can
