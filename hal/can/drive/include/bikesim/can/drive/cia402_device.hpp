#pragma once
// CiA 402 device side (the drive emulator of tools/bikesim-rig; also the executable spec of what the master
// expects): the state machine of IEC 61800-7-201 figure 7.2 driven by controlwords. Not linked into bikesimd.
#include <cstdint>

#include "bikesim/can/cia402.hpp"

namespace bikesim::can {

// Device side: applies a controlword to the state (CiA 402 figure 7.2 transitions 2-16), the fault entry and
// the completion of fault reaction / quick stop. `stopped` says whether the motor has come to rest.
class Cia402Device {
 public:
  Cia402Device() { reset(); }
  void reset() {  // power-on: transitions 0 and 1
    state_ = Cia402State::kSwitchOnDisabled;
    last_cw_ = 0;
  }
  void apply_controlword(std::uint16_t cw);
  void set_fault() {
    if (state_ != Cia402State::kFault) state_ = Cia402State::kFaultReactionActive;
  }
  // Completes fault reaction (-> Fault) and quick stop (-> Switch on disabled) once the motor is at rest.
  void update(bool motor_stopped);
  [[nodiscard]] Cia402State state() const { return state_; }
  [[nodiscard]] std::uint16_t statusword() const;
  // Power to the motor and the velocity command followed.
  [[nodiscard]] bool operation_enabled() const { return state_ == Cia402State::kOperationEnabled; }
  // The motor is being braked to rest (quick stop, fault reaction).
  [[nodiscard]] bool braking() const {
    return state_ == Cia402State::kQuickStopActive || state_ == Cia402State::kFaultReactionActive;
  }

 private:
  Cia402State state_ = Cia402State::kSwitchOnDisabled;
  std::uint16_t last_cw_ = 0;
};

}  // namespace bikesim::can
