#include "bikesim/can/drive/cia402_device.hpp"

namespace bikesim::can {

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
      if (switch_on)
        state_ = Cia402State::kSwitchedOn;  // 3
      else if (enable)
        state_ = Cia402State::kOperationEnabled;  // 3 + 4
      else if (disable_voltage || quick_stop)
        state_ = Cia402State::kSwitchOnDisabled;  // 7
      break;
    case Cia402State::kSwitchedOn:
      if (enable)
        state_ = Cia402State::kOperationEnabled;  // 4
      else if (shutdown)
        state_ = Cia402State::kReadyToSwitchOn;  // 6
      else if (disable_voltage || quick_stop)
        state_ = Cia402State::kSwitchOnDisabled;  // 10
      break;
    case Cia402State::kOperationEnabled:
      if (switch_on)
        state_ = Cia402State::kSwitchedOn;  // 5
      else if (shutdown)
        state_ = Cia402State::kReadyToSwitchOn;  // 8
      else if (disable_voltage)
        state_ = Cia402State::kSwitchOnDisabled;  // 9
      else if (quick_stop)
        state_ = Cia402State::kQuickStopActive;  // 11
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
  if (state_ == Cia402State::kQuickStopActive)
    state_ = Cia402State::kSwitchOnDisabled;                                      // 12 (quick stop option 2)
  if (state_ == Cia402State::kFaultReactionActive) state_ = Cia402State::kFault;  // 14
}

std::uint16_t Cia402Device::statusword() const {
  std::uint16_t s = sw::kRemote;
  switch (state_) {
    case Cia402State::kNotReadyToSwitchOn: break;
    case Cia402State::kSwitchOnDisabled: s |= sw::kSwitchOnDisabled; break;
    case Cia402State::kReadyToSwitchOn:
      s |= sw::kQuickStop | sw::kVoltageEnabled | sw::kReadyToSwitchOn;
      break;
    case Cia402State::kSwitchedOn:
      s |= sw::kQuickStop | sw::kVoltageEnabled | sw::kReadyToSwitchOn | sw::kSwitchedOn;
      break;
    case Cia402State::kOperationEnabled:
      s |= sw::kQuickStop | sw::kVoltageEnabled | sw::kReadyToSwitchOn | sw::kSwitchedOn |
           sw::kOperationEnabled;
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
