#include "bikesim/can/cia402.hpp"

#include <cstdio>

namespace bikesim::can {

// CiA 402 (IEC 61800-7-201) table 7.4: statusword patterns of the states.
Cia402State decode_statusword(std::uint16_t s) {
  if ((s & 0x4F) == 0x00) return Cia402State::kNotReadyToSwitchOn;
  if ((s & 0x4F) == 0x40) return Cia402State::kSwitchOnDisabled;
  if ((s & 0x6F) == 0x21) return Cia402State::kReadyToSwitchOn;
  if ((s & 0x6F) == 0x23) return Cia402State::kSwitchedOn;
  if ((s & 0x6F) == 0x27) return Cia402State::kOperationEnabled;
  if ((s & 0x6F) == 0x07) return Cia402State::kQuickStopActive;
  if ((s & 0x4F) == 0x0F) return Cia402State::kFaultReactionActive;
  if ((s & 0x4F) == 0x08) return Cia402State::kFault;
  // Patterns outside the table (e.g. 0x01 without bit 5): treat as not ready, never as enabled.
  return Cia402State::kNotReadyToSwitchOn;
}

const char* cia402_state_name(Cia402State s) {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn: return "Not ready to switch on";
    case Cia402State::kSwitchOnDisabled: return "Switch on disabled";
    case Cia402State::kReadyToSwitchOn: return "Ready to switch on";
    case Cia402State::kSwitchedOn: return "Switched on";
    case Cia402State::kOperationEnabled: return "Operation enabled";
    case Cia402State::kQuickStopActive: return "Quick stop active";
    case Cia402State::kFaultReactionActive: return "Fault reaction active";
    case Cia402State::kFault: return "Fault";
  }
  return "invalid";
}

const char* describe_statusword(std::uint16_t s, char* buf, unsigned size) {
  std::snprintf(buf, size, "statusword 0x%04X = %s", s, cia402_state_name(decode_statusword(s)));
  return buf;
}

std::uint16_t controlword_towards_enabled(Cia402State s) {
  switch (s) {
    case Cia402State::kSwitchOnDisabled: return cw::kShutdown;
    case Cia402State::kReadyToSwitchOn: return cw::kSwitchOn;
    case Cia402State::kSwitchedOn:
    case Cia402State::kOperationEnabled: return cw::kEnableOperation;
    case Cia402State::kFault: return cw::kFaultReset;
    case Cia402State::kNotReadyToSwitchOn:
    case Cia402State::kQuickStopActive:
    case Cia402State::kFaultReactionActive: return cw::kDisableVoltage;
  }
  return cw::kDisableVoltage;
}

}  // namespace bikesim::can
