#include "bikesim/can/emcy.hpp"

#include <cstring>

#include "bikesim/can/canopen_ids.hpp"
#include "code_names.hpp"

namespace bikesim::can {
namespace {
// CiA 301 v4.2.0 table 21 "Emergency error codes", plus the CiA 402 (IEC 61800-7-201) codes a drive sends.
constexpr detail::CodeName<std::uint16_t> kCodes[] = {
    {0x0000, "Error reset or no error"},
    {0x1000, "Generic error"},
    {0x2000, "Current"},
    {0x2100, "Current, device input side"},
    {0x2200, "Current inside the device"},
    {0x2300, "Current, device output side"},
    {0x2310, "Continuous over-current"},
    {0x2320, "Short circuit / earth leakage"},
    {0x3000, "Voltage"},
    {0x3100, "Mains voltage"},
    {0x3200, "Voltage inside the device"},
    {0x3210, "DC link over-voltage"},
    {0x3220, "DC link under-voltage"},
    {0x3300, "Output voltage"},
    {0x4000, "Temperature"},
    {0x4100, "Ambient temperature"},
    {0x4200, "Device temperature"},
    {0x4210, "Excess temperature device"},
    {0x4300, "Drive temperature"},
    {0x5000, "Device hardware"},
    {0x5500, "Data storage"},
    {0x6000, "Device software"},
    {0x6100, "Internal software"},
    {0x6200, "User software"},
    {0x6300, "Data set"},
    {0x7000, "Additional modules"},
    {0x7100, "Power"},
    {0x7300, "Sensor"},
    {0x7305, "Incremental sensor 1 fault"},
    {0x7500, "Communication (drive)"},
    {0x8000, "Monitoring"},
    {0x8100, "Communication"},
    {0x8110, "CAN overrun (objects lost)"},
    {0x8120, "CAN in error passive mode"},
    {0x8130, "Life guard error or heartbeat error"},
    {0x8140, "Recovered from bus off"},
    {0x8150, "CAN-ID collision"},
    {0x8200, "Protocol error"},
    {0x8210, "PDO not processed due to length error"},
    {0x8220, "PDO length exceeded"},
    {0x8230, "DAM MPDO not processed, destination object not available"},
    {0x8240, "Unexpected SYNC data length"},
    {0x8250, "RPDO timeout"},
    {0x8300, "Torque control"},
    {0x8400, "Velocity speed controller"},
    {0x8500, "Position controller"},
    {0x8611, "Following error"},
    {0x9000, "External error"},
    {0xF000, "Additional functions"},
    {0xFF00, "Device specific"},
};

const char* exact(std::uint16_t code) { return detail::find_code_name(kCodes, code); }

constexpr const char* kRegisterBits[8] = {"generic error",
                                          "current",
                                          "voltage",
                                          "temperature",
                                          "communication error",
                                          "device profile specific",
                                          "reserved",
                                          "manufacturer specific"};
}  // namespace

bool decode_emcy(const CanFrame& f, EmcyMessage& out) {
  if (f.rtr || f.dlc != 8 || f.id <= kCobEmcyBase || f.id > kCobEmcyBase + kMaxNodeId) return false;
  out.node_id = static_cast<std::uint8_t>(f.id - kCobEmcyBase);
  out.error_code = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
  out.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) out.manufacturer[i] = f.data[3 + i];
  return true;
}

CanFrame encode_emcy(const EmcyMessage& m) {
  CanFrame f;
  f.id = emcy_cob(m.node_id);
  f.dlc = 8;
  f.data[0] = static_cast<std::uint8_t>(m.error_code & 0xFF);
  f.data[1] = static_cast<std::uint8_t>(m.error_code >> 8);
  f.data[2] = m.error_register;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = m.manufacturer[i];
  return f;
}

const char* emcy_error_code_name(std::uint16_t code) {
  if (const char* n = exact(code)) return n;
  for (std::uint16_t mask : {std::uint16_t{0xFFF0}, std::uint16_t{0xFF00}, std::uint16_t{0xF000}}) {
    const auto masked = static_cast<std::uint16_t>(code & mask);
    if (masked == 0) break;
    if (const char* n = exact(masked)) return n;
  }
  return "unknown error code";
}

const char* emcy_error_register_names(std::uint8_t reg, char* buf, std::size_t size) {
  if (size == 0) return buf;
  buf[0] = '\0';
  if (reg == 0) {
    std::strncpy(buf, "no error", size - 1);
    buf[size - 1] = '\0';
    return buf;
  }
  std::size_t used = 0;
  for (int bit = 0; bit < 8; ++bit) {
    if (!(reg & (1u << bit))) continue;
    const char* name = kRegisterBits[bit];
    const std::size_t need = std::strlen(name) + (used ? 2 : 0);
    if (used + need + 1 > size) break;
    if (used) {
      std::memcpy(buf + used, ", ", 2);
      used += 2;
    }
    std::memcpy(buf + used, name, std::strlen(name));
    used += std::strlen(name);
    buf[used] = '\0';
  }
  return buf;
}

}  // namespace bikesim::can
