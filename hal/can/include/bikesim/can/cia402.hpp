#pragma once
// CiA 402 (IEC 61800-7-201) power drive profile, the master's side: the objects used, statusword decoding,
// controlword commands. The device-side state machine is Cia402Device (bikesim/can/drive/cia402_device.hpp).
#include <cstdint>

namespace bikesim::can {

// Objects of the drive profile used here.
namespace od402 {
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kQuickStopOptionCode = 0x605A;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
inline constexpr std::uint16_t kVelocityActual = 0x606C;
inline constexpr std::uint16_t kTorqueActual = 0x6077;
inline constexpr std::uint16_t kTargetVelocity = 0x60FF;
inline constexpr std::uint16_t kTargetTorque = 0x6071;  // int16, per mille of rated torque (0x6076)
inline constexpr std::uint16_t kSupportedDriveModes = 0x6502;
}  // namespace od402

enum class Cia402Mode : std::int8_t {
  kProfileVelocity = 3,
  kProfileTorque = 4,
  kCyclicSyncVelocity = 9,
  kCyclicSyncTorque = 10,
};
[[nodiscard]] constexpr bool is_torque_mode(Cia402Mode m) {
  return m == Cia402Mode::kProfileTorque || m == Cia402Mode::kCyclicSyncTorque;
}
// 0x6502 bits: bit 2 = pv, bit 3 = tq, bit 8 = csv, bit 9 = cst.
inline constexpr std::uint32_t kSupportsPv = 1u << 2;
inline constexpr std::uint32_t kSupportsTq = 1u << 3;
inline constexpr std::uint32_t kSupportsCsv = 1u << 8;
inline constexpr std::uint32_t kSupportsCst = 1u << 9;

enum class Cia402State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

Cia402State decode_statusword(std::uint16_t sw);
const char* cia402_state_name(Cia402State s);
// The power stage is on (the motor can produce torque): operation enabled, quick stop active, fault reaction
// active.
constexpr bool cia402_powered(Cia402State s) {
  return s == Cia402State::kOperationEnabled || s == Cia402State::kQuickStopActive ||
         s == Cia402State::kFaultReactionActive;
}
// "0x0237 = Operation enabled" into buf.
const char* describe_statusword(std::uint16_t sw, char* buf, unsigned size);

// Controlword commands (CiA 402 table 7.3; bit 7 = fault reset, acted on its rising edge).
namespace cw {
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kDisableOperation = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kFaultReset = 0x0080;
}  // namespace cw

// Statusword bits.
namespace sw {
inline constexpr std::uint16_t kReadyToSwitchOn = 1u << 0;
inline constexpr std::uint16_t kSwitchedOn = 1u << 1;
inline constexpr std::uint16_t kOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kFault = 1u << 3;
inline constexpr std::uint16_t kVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kQuickStop = 1u << 5;  // 0 = quick stop active
inline constexpr std::uint16_t kSwitchOnDisabled = 1u << 6;
inline constexpr std::uint16_t kWarning = 1u << 7;
inline constexpr std::uint16_t kRemote = 1u << 9;
inline constexpr std::uint16_t kTargetReached = 1u << 10;
}  // namespace sw

// The controlword that moves the drive one step towards "Operation enabled" from `s`
// (fault: fault reset; the caller makes the 0 -> 0x80 edge).
std::uint16_t controlword_towards_enabled(Cia402State s);

}  // namespace bikesim::can
