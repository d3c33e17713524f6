// The text of each SocketCanError kind (describe()), the text SocketCanSetupError carries, and option names.
// The set-up texts are the ones bikesimd, bikesim-rig and bikesim-can-master print: they must not drift.
#include <doctest/doctest.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <string>

#include "bikesim/can/socketcan_error.hpp"

using namespace bikesim::can;
using K = SocketCanErrorKind;

namespace {
std::string text(K kind, int sys_errno = 0, std::uint32_t value = 0, std::uint32_t value2 = 0) {
  return describe({.kind = kind, .sys_errno = sys_errno, .value = value, .value2 = value2}, "can0");
}
std::string enodev_text() {
  return std::string(std::strerror(ENODEV)) + " (errno " + std::to_string(ENODEV) + ")";
}
}  // namespace

TEST_CASE("each interface failure names the interface, the cause and the mending command") {
  CHECK(text(K::kBadInterfaceName, 0, 27) ==
        "CAN interface 'can0': an interface name has 1 to 15 characters");
  CHECK(text(K::kBadErrorMask, 0, 0x80000000u) ==
        "CAN interface 'can0': error mask has bits outside CAN_ERR_MASK (0x1FFFFFFF)");
  CHECK(text(K::kNoSocketCan, EAFNOSUPPORT) ==
        "CAN interface 'can0': this kernel has no SocketCAN (PF_CAN) support; run the test in the VM harness "
        "(tests/vm/run-in-vm) or load the can and can_raw modules");
  CHECK(text(K::kSocketFailed, ENODEV) ==
        "CAN interface 'can0': socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + enodev_text());
  CHECK(text(K::kNoSuchInterface) ==
        "CAN interface 'can0' does not exist (list them with 'ip link show'; a virtual one is made with "
        "'ip link add dev can0 type vcan && ip link set up can0')");
  CHECK(text(K::kInterfaceIndexFailed, ENODEV) ==
        "CAN interface 'can0': SIOCGIFINDEX failed: " + enodev_text());
  CHECK(
      text(K::kInterfaceDown) ==
      "CAN interface 'can0' is down (bring it up with 'ip link set up can0', for a real controller with its "
      "bitrate: 'ip link set can0 up type can bitrate 1000000')");
  CHECK(text(K::kNotCanInterface) ==
        "CAN interface 'can0' is not a CAN interface (its link type is not 'can')");
  CHECK(text(K::kBindFailed, ENODEV) == "CAN interface 'can0': bind failed: " + enodev_text());
}

TEST_CASE("option, call and filter failures carry their numbers into the text") {
  const SocketCanError option{
      .kind = K::kOptionFailed, .option = SocketCanOption::kReceiveBuffer, .sys_errno = ENODEV};
  CHECK(describe(option, "can0") == "CAN interface 'can0': setsockopt SO_RCVBUF failed: " + enodev_text());
  const SocketCanError not_open{.kind = K::kNotOpen, .call = SocketCanCall::kAcceptAllIds};
  CHECK(describe(not_open, "can0") == "CAN interface 'can0': accept_all_ids before a successful open");
  CHECK(text(K::kTooManyFilters, 0, 65) ==
        "CAN interface 'can0': 65 receive filters requested, at most 64 allowed");
  CHECK(text(K::kFilterIdNot11Bit, 0, 2048) ==
        "CAN interface 'can0': receive filter id 2048 is not an 11-bit id (0..2047)");
}

TEST_CASE("the per-cycle failures are described from their numbers") {
  CHECK(text(K::kSendInvalidFrame, 0, 0x900, 1) ==
        "CAN interface 'can0': send of an invalid frame (id 2304, DLC 1; allowed: id 0..2047, DLC 0..8)");
  CHECK(text(K::kSendFailed, ENODEV) == "CAN interface 'can0': send failed: " + enodev_text());
  CHECK(text(K::kSendFailed, 0, 4) == "CAN interface 'can0': send took 4 bytes of a frame");
  CHECK(text(K::kReceiveFailed, ENODEV) == "CAN interface 'can0': recvmsg failed: " + enodev_text());
  CHECK(text(K::kNone) == "CAN interface 'can0': no error");
}

TEST_CASE("every kind and every option has its own text") {
  std::set<std::string> texts;
  const auto last = static_cast<unsigned>(K::kReceiveFailed);
  for (unsigned k = 0; k <= last; ++k) {
    const std::string t = text(static_cast<K>(k), ENODEV, 3);
    CHECK_MESSAGE(t.find("unknown error kind") == std::string::npos, t);
    texts.insert(t);
  }
  CHECK(texts.size() == last + 1);
  CHECK(text(static_cast<K>(last + 1)).find("unknown error kind " + std::to_string(last + 1)) !=
        std::string::npos);

  std::set<std::string> names;
  const auto last_option = static_cast<unsigned>(SocketCanOption::kReceiveBuffer);
  for (unsigned o = 1; o <= last_option; ++o)
    names.insert(socketcan_option_name(static_cast<SocketCanOption>(o)));
  CHECK(names.size() == last_option);
  CHECK_FALSE(names.contains(""));
  CHECK(std::string(socketcan_option_name(SocketCanOption::kNone)).empty());
}

TEST_CASE("SocketCanSetupError carries the numbers and their text") {
  const SocketCanError error{.kind = K::kFilterIdNot11Bit, .value = 4095};
  const SocketCanSetupError thrown(error, "vcan0");
  CHECK(thrown.error() == error);
  CHECK(std::string(thrown.what()) == describe(error, "vcan0"));
  CHECK(std::string(thrown.what()).find("'vcan0'") != std::string::npos);
}
