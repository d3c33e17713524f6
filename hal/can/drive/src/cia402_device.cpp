#include "bikesim/can/drive/cia402_device.hpp"

namespace bikesim::can {

namespace {

// The device control commands of CiA 402 (IEC 61800-7-201, the controlword's command coding), from its bits
// 0-3 and 7. Their bit patterns are disjoint: a controlword is one of them at most, none while bit 7 (fault
// reset) is set.
enum class DeviceCommand { kNone, kShutdown, kSwitchOn, kEnableOperation, kDisableVoltage, kQuickStop };

DeviceCommand command_of(std::uint16_t c) {
  if ((c & 0x82) == 0x00) return DeviceCommand::kDisableVoltage;
  if ((c & 0x86) == 0x02) return DeviceCommand::kQuickStop;
  if ((c & 0x87) == 0x06) return DeviceCommand::kShutdown;
  if ((c & 0x8F) == 0x07) return DeviceCommand::kSwitchOn;  // also "disable operation" (transition 5)
  if ((c & 0x8F) == 0x0F) return DeviceCommand::kEnableOperation;
  return DeviceCommand::kNone;
}

struct Transition {
  Cia402State from;
  DeviceCommand command;
  Cia402State to;
};

// The transitions of figure 7.2 that a command drives, numbered as there; any other command leaves the state
// as it is. Fault reset (15) acts on an edge and is apart; 13 and 14 (fault) and the end of a quick stop (12
// without a command) come from set_fault() and update().
using S = Cia402State;
using C = DeviceCommand;
constexpr Transition kTransitions[] = {
    {S::kSwitchOnDisabled, C::kShutdown, S::kReadyToSwitchOn},         // 2
    {S::kReadyToSwitchOn, C::kSwitchOn, S::kSwitchedOn},               // 3
    {S::kReadyToSwitchOn, C::kEnableOperation, S::kOperationEnabled},  // 3 + 4
    {S::kReadyToSwitchOn, C::kDisableVoltage, S::kSwitchOnDisabled},   // 7
    {S::kReadyToSwitchOn, C::kQuickStop, S::kSwitchOnDisabled},        // 7
    {S::kSwitchedOn, C::kEnableOperation, S::kOperationEnabled},       // 4
    {S::kSwitchedOn, C::kShutdown, S::kReadyToSwitchOn},               // 6
    {S::kSwitchedOn, C::kDisableVoltage, S::kSwitchOnDisabled},        // 10
    {S::kSwitchedOn, C::kQuickStop, S::kSwitchOnDisabled},             // 10
    {S::kOperationEnabled, C::kSwitchOn, S::kSwitchedOn},              // 5
    {S::kOperationEnabled, C::kShutdown, S::kReadyToSwitchOn},         // 8
    {S::kOperationEnabled, C::kDisableVoltage, S::kSwitchOnDisabled},  // 9
    {S::kOperationEnabled, C::kQuickStop, S::kQuickStopActive},        // 11
    {S::kQuickStopActive, C::kDisableVoltage, S::kSwitchOnDisabled},   // 12
};

}  // namespace

void Cia402Device::apply_controlword(std::uint16_t c) {
  const bool fault_reset_edge = (c & cw::kFaultReset) && !(last_cw_ & cw::kFaultReset);
  last_cw_ = c;
  if (state_ == Cia402State::kFault) {
    if (fault_reset_edge) state_ = Cia402State::kSwitchOnDisabled;  // 15
    return;
  }
  const DeviceCommand command = command_of(c);
  for (const Transition& t : kTransitions) {
    if (t.from == state_ && t.command == command) {
      state_ = t.to;
      return;
    }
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
