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

void Cia402Device::apply_controlword(std::uint16_t c) {
  const bool fault_reset_edge = (c & cw::kFaultReset) && !(last_cw_ & cw::kFaultReset);
  last_cw_ = c;
  const bool disable_voltage = (c & 0x82) == 0x00;
  const bool quick_stop = (c & 0x86) == 0x02;
  const bool shutdown = (c & 0x87) == 0x06;
  const bool switch_on = (c & 0x8F) == 0x07;  // also "disable operation"
  const bool enable = (c & 0x8F) == 0x0F;
  switch (state_) {
    case Cia402State::kNotReadyToSwitchOn: break;
    case Cia402State::kSwitchOnDisabled:
      if (shutdown) state_ = Cia402State::kReadyToSwitchOn;  // 2
      break;
    case Cia402State::kReadyToSwitchOn:
      if (switch_on) state_ = Cia402State::kSwitchedOn;                 // 3
      else if (enable) state_ = Cia402State::kOperationEnabled;          // 3 + 4
      else if (disable_voltage || quick_stop) state_ = Cia402State::kSwitchOnDisabled;  // 7
      break;
    case Cia402State::kSwitchedOn:
      if (enable) state_ = Cia402State::kOperationEnabled;                   // 4
      else if (shutdown) state_ = Cia402State::kReadyToSwitchOn;             // 6
      else if (disable_voltage || quick_stop) state_ = Cia402State::kSwitchOnDisabled;  // 10
      break;
    case Cia402State::kOperationEnabled:
      if (switch_on) state_ = Cia402State::kSwitchedOn;                 // 5
      else if (shutdown) state_ = Cia402State::kReadyToSwitchOn;        // 8
      else if (disable_voltage) state_ = Cia402State::kSwitchOnDisabled;  // 9
      else if (quick_stop) state_ = Cia402State::kQuickStopActive;      // 11
      break;
    case Cia402State::kQuickStopActive:
      if (disable_voltage) state_ = Cia402State::kSwitchOnDisabled;  // 12
      break;
    case Cia402State::kFaultReactionActive: break;  // 14 happens in update()
    case Cia402State::kFault:
      if (fault_reset_edge) state_ = Cia402State::kSwitchOnDisabled;  // 15
      break;
  }
}

void Cia402Device::update(bool motor_stopped) {
  if (!motor_stopped) return;
  if (state_ == Cia402State::kQuickStopActive) state_ = Cia402State::kSwitchOnDisabled;  // 12 (quick stop option 2)
  if (state_ == Cia402State::kFaultReactionActive) state_ = Cia402State::kFault;        // 14
}

std::uint16_t Cia402Device::statusword() const {
  std::uint16_t s = sw::kRemote;
  switch (state_) {
    case Cia402State::kNotReadyToSwitchOn: break;
    case Cia402State::kSwitchOnDisabled: s |= sw::kSwitchOnDisabled; break;
    case Cia402State::kReadyToSwitchOn: s |= sw::kQuickStop | sw::kVoltageEnabled | sw::kReadyToSwitchOn; break;
    case Cia402State::kSwitchedOn:
      s |= sw::kQuickStop | sw::kVoltageEnabled | sw::kReadyToSwitchOn | sw::kSwitchedOn;
      break;
    case Cia402State::kOperationEnabled:
      s |= sw::kQuickStop | sw::kVoltageEnabled | sw::kReadyToSwitchOn | sw::kSwitchedOn | sw::kOperationEnabled;
      break;
    case Cia402State::kQuickStopActive:
      s |= sw::kVoltageEnabled | sw::kReadyToSwitchOn | sw::kSwitchedOn | sw::kOperationEnabled;
      break;
    case Cia402State::kFaultReactionActive:
      s |= sw::kVoltageEnabled | sw::kFault | sw::kReadyToSwitchOn | sw::kSwitchedOn | sw::kOperationEnabled;
      break;
    case Cia402State::kFault: s |= sw::kFault | sw::kVoltageEnabled; break;
  }
  return static_cast<std::uint16_t>(s);
}

}  // namespace bikesim::can
