#include "bikesim/can/socketcan_error.hpp"

#include <net/if.h>

#include <cstring>

#include "bikesim/can/socketcan_bus.hpp"

namespace bikesim::can {

namespace {

std::string errno_text(int err) {
  return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")";
}

const char* call_name(SocketCanCall call) {
  switch (call) {
    case SocketCanCall::kSetFilters: return "set_filters";
    case SocketCanCall::kAcceptAllIds: return "accept_all_ids";
    case SocketCanCall::kSetErrorMask: return "set_error_mask";
    case SocketCanCall::kSend: return "send";
    case SocketCanCall::kNone: break;
  }
  return "a call";
}

}  // namespace

const char* socketcan_option_name(SocketCanOption option) {
  switch (option) {
    case SocketCanOption::kLoopback: return "CAN_RAW_LOOPBACK";
    case SocketCanOption::kReceiveOwn: return "CAN_RAW_RECV_OWN_MSGS";
    case SocketCanOption::kErrorFilter: return "CAN_RAW_ERR_FILTER";
    case SocketCanOption::kFilter: return "CAN_RAW_FILTER";
    case SocketCanOption::kTimestampNs: return "SO_TIMESTAMPNS";
    case SocketCanOption::kRxQueueOverflow: return "SO_RXQ_OVFL";
    case SocketCanOption::kSendBuffer: return "SO_SNDBUF";
    case SocketCanOption::kReceiveBuffer: return "SO_RCVBUF";
    case SocketCanOption::kNone: break;
  }
  return "";
}

std::string describe(const SocketCanError& e, std::string_view interface) {
  const std::string itf(interface);
  const std::string name = "CAN interface '" + itf + "'";
  using K = SocketCanErrorKind;
  switch (e.kind) {
    case K::kNone: return name + ": no error";
    case K::kBadInterfaceName:
      return name + ": an interface name has 1 to " + std::to_string(IFNAMSIZ - 1) + " characters";
    case K::kBadErrorMask: return name + ": error mask has bits outside CAN_ERR_MASK (0x1FFFFFFF)";
    case K::kNoSocketCan:
      return name +
             ": this kernel has no SocketCAN (PF_CAN) support; run the test in the VM harness "
             "(tests/vm/run-in-vm) or load the can and can_raw modules";
    case K::kSocketFailed:
      return name + ": socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + errno_text(e.sys_errno);
    case K::kNoSuchInterface:
      return name +
             " does not exist (list them with 'ip link show'; a virtual one is made with 'ip link add dev " +
             itf + " type vcan && ip link set up " + itf + "')";
    case K::kInterfaceDown:
      return name + " is down (bring it up with 'ip link set up " + itf +
             "', for a real controller with its bitrate: 'ip link set " + itf +
             " up type can bitrate 1000000')";
    case K::kNotCanInterface: return name + " is not a CAN interface (its link type is not 'can')";
    case K::kInterfaceIndexFailed: return name + ": SIOCGIFINDEX failed: " + errno_text(e.sys_errno);
    case K::kOptionFailed:
      return name + ": setsockopt " + socketcan_option_name(e.option) + " failed: " + errno_text(e.sys_errno);
    case K::kBindFailed: return name + ": bind failed: " + errno_text(e.sys_errno);
    case K::kNotOpen: return name + ": " + call_name(e.call) + " before a successful open";
    case K::kTooManyFilters:
      return name + ": " + std::to_string(e.value) + " receive filters requested, at most " +
             std::to_string(SocketCanBus::kMaxFilters) + " allowed";
    case K::kFilterIdNot11Bit:
      return name + ": receive filter id " + std::to_string(e.value) + " is not an 11-bit id (0..2047)";
    case K::kSendInvalidFrame:
      return name + ": send of an invalid frame (id " + std::to_string(e.value) + ", DLC " +
             std::to_string(e.value2) + "; allowed: id 0..2047, DLC 0..8)";
    case K::kSendFailed:
      if (e.sys_errno == 0) return name + ": send took " + std::to_string(e.value) + " bytes of a frame";
      return name + ": send failed: " + errno_text(e.sys_errno);
    case K::kReceiveFailed: return name + ": recvmsg failed: " + errno_text(e.sys_errno);
  }
  return name + ": unknown error kind " + std::to_string(static_cast<unsigned>(e.kind));
}

}  // namespace bikesim::can
