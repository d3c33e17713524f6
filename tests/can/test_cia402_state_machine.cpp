// CiA 402 power state machine: statusword decoding, the device-side transitions, and the master's controlword
// sequence towards "Operation enabled".
#include <doctest/doctest.h>

#include <string>

#include "bikesim/can/drive/cia402_device.hpp"

using namespace bikesim::can;

TEST_CASE("statusword patterns decode to the eight states, ignoring the other bits") {
  CHECK(decode_statusword(0x0000) == Cia402State::kNotReadyToSwitchOn);
  CHECK(decode_statusword(0x0040) == Cia402State::kSwitchOnDisabled);
  CHECK(decode_statusword(0x0250) == Cia402State::kSwitchOnDisabled);  // + voltage, remote
  CHECK(decode_statusword(0x0021) == Cia402State::kReadyToSwitchOn);
  CHECK(decode_statusword(0x0231) == Cia402State::kReadyToSwitchOn);
  CHECK(decode_statusword(0x0023) == Cia402State::kSwitchedOn);
  CHECK(decode_statusword(0x0027) == Cia402State::kOperationEnabled);
  CHECK(decode_statusword(0x0637) == Cia402State::kOperationEnabled);  // + target reached, remote
  CHECK(decode_statusword(0x0007) == Cia402State::kQuickStopActive);
  CHECK(decode_statusword(0x000F) == Cia402State::kFaultReactionActive);
  CHECK(decode_statusword(0x0008) == Cia402State::kFault);
  CHECK(decode_statusword(0x0218) == Cia402State::kFault);
  CHECK(decode_statusword(0x00A8) == Cia402State::kFault);  // + warning
  char buf[64];
  CHECK(std::string(describe_statusword(0x0237, buf, sizeof buf)) == "statusword 0x0237 = Operation enabled");
  CHECK(std::string(cia402_state_name(Cia402State::kQuickStopActive)) == "Quick stop active");
}

TEST_CASE("device statusword round-trips through the decoder in every state") {
  Cia402Device d;
  CHECK(decode_statusword(d.statusword()) == Cia402State::kSwitchOnDisabled);
  d.apply_controlword(cw::kShutdown);
  CHECK(d.state() == Cia402State::kReadyToSwitchOn);
  CHECK(decode_statusword(d.statusword()) == Cia402State::kReadyToSwitchOn);
  d.apply_controlword(cw::kSwitchOn);
  CHECK(d.state() == Cia402State::kSwitchedOn);
  CHECK(decode_statusword(d.statusword()) == Cia402State::kSwitchedOn);
  d.apply_controlword(cw::kEnableOperation);
  CHECK(d.operation_enabled());
  CHECK(decode_statusword(d.statusword()) == Cia402State::kOperationEnabled);
  d.apply_controlword(cw::kQuickStop);
  CHECK(d.state() == Cia402State::kQuickStopActive);
  CHECK(decode_statusword(d.statusword()) == Cia402State::kQuickStopActive);
  CHECK(d.braking());
  d.update(false);
  CHECK(d.state() == Cia402State::kQuickStopActive);  // still moving
  d.update(true);
  CHECK(d.state() == Cia402State::kSwitchOnDisabled);
  d.set_fault();
  CHECK(d.state() == Cia402State::kFaultReactionActive);
  CHECK(decode_statusword(d.statusword()) == Cia402State::kFaultReactionActive);
  d.update(true);
  CHECK(d.state() == Cia402State::kFault);
  CHECK(decode_statusword(d.statusword()) == Cia402State::kFault);
}

TEST_CASE("transitions that CiA 402 does not allow are ignored") {
  Cia402Device d;
  d.apply_controlword(cw::kEnableOperation);  // from Switch on disabled: needs shutdown first
  CHECK(d.state() == Cia402State::kSwitchOnDisabled);
  d.apply_controlword(cw::kSwitchOn);
  CHECK(d.state() == Cia402State::kSwitchOnDisabled);
  // Fault: only the rising edge of bit 7 resets it.
  d.set_fault();
  d.update(true);
  d.apply_controlword(cw::kEnableOperation);
  CHECK(d.state() == Cia402State::kFault);
  d.apply_controlword(cw::kFaultReset);
  CHECK(d.state() == Cia402State::kSwitchOnDisabled);
  d.set_fault();
  d.update(true);
  d.apply_controlword(cw::kFaultReset);  // bit 7 still set: no edge
  CHECK(d.state() == Cia402State::kFault);
  d.apply_controlword(cw::kDisableVoltage);
  d.apply_controlword(cw::kFaultReset);
  CHECK(d.state() == Cia402State::kSwitchOnDisabled);
  // Fault reaction ignores every command until the motor is at rest.
  d.apply_controlword(cw::kShutdown);
  d.apply_controlword(cw::kEnableOperation);
  d.set_fault();
  d.apply_controlword(cw::kDisableVoltage);
  CHECK(d.state() == Cia402State::kFaultReactionActive);
}

TEST_CASE("disable voltage and shutdown leave every powered state") {
  for (std::uint16_t c : {cw::kDisableVoltage, cw::kShutdown, cw::kDisableOperation}) {
    Cia402Device d;
    d.apply_controlword(cw::kShutdown);
    d.apply_controlword(cw::kEnableOperation);  // transitions 3 + 4 at once
    REQUIRE(d.operation_enabled());
    d.apply_controlword(c);
    CHECK_FALSE(d.operation_enabled());
    if (c == cw::kDisableVoltage) CHECK(d.state() == Cia402State::kSwitchOnDisabled);
    if (c == cw::kShutdown) CHECK(d.state() == Cia402State::kReadyToSwitchOn);
    if (c == cw::kDisableOperation) CHECK(d.state() == Cia402State::kSwitchedOn);
  }
  Cia402Device q;
  q.apply_controlword(cw::kShutdown);
  q.apply_controlword(cw::kEnableOperation);
  q.apply_controlword(cw::kQuickStop);
  q.apply_controlword(cw::kDisableVoltage);  // transition 12
  CHECK(q.state() == Cia402State::kSwitchOnDisabled);
}

TEST_CASE("the master's controlword sequence reaches Operation enabled from every state") {
  const Cia402State starts[] = {Cia402State::kSwitchOnDisabled, Cia402State::kReadyToSwitchOn,
                                Cia402State::kSwitchedOn, Cia402State::kQuickStopActive, Cia402State::kFault};
  for (Cia402State start : starts) {
    CAPTURE(cia402_state_name(start));
    Cia402Device d;
    switch (start) {
      case Cia402State::kReadyToSwitchOn: d.apply_controlword(cw::kShutdown); break;
      case Cia402State::kSwitchedOn:
        d.apply_controlword(cw::kShutdown);
        d.apply_controlword(cw::kSwitchOn);
        break;
      case Cia402State::kQuickStopActive:
        d.apply_controlword(cw::kShutdown);
        d.apply_controlword(cw::kEnableOperation);
        d.apply_controlword(cw::kQuickStop);
        break;
      case Cia402State::kFault:
        d.set_fault();
        d.update(true);
        break;
      default: break;
    }
    REQUIRE(d.state() == start);
    std::uint16_t last = 0x00;
    int steps = 0;
    while (decode_statusword(d.statusword()) != Cia402State::kOperationEnabled && steps < 10) {
      std::uint16_t c = controlword_towards_enabled(decode_statusword(d.statusword()));
      if (c == cw::kFaultReset && (last & cw::kFaultReset)) c = cw::kFaultReset;
      d.apply_controlword(c);
      last = c;
      ++steps;
    }
    CHECK(d.operation_enabled());
    CHECK(steps <= 4);
  }
  CHECK(controlword_towards_enabled(Cia402State::kOperationEnabled) == cw::kEnableOperation);
}
