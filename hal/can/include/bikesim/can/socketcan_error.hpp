#pragma once
// Why a SocketCanBus call failed, as a kind plus numbers (docs/design.md §12). The set-up calls throw a
// SocketCanSetupError carrying one; send() and receive() only record the last one
// (SocketCanBus::last_io_error()), so the RT path keeps numbers and the text is made later, off the RT
// thread, by describe().
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace bikesim::can {

enum class SocketCanErrorKind : std::uint8_t {
  kNone = 0,
  // set-up (open, set_filters, accept_all_ids, set_error_mask): thrown
  kBadInterfaceName,  // value = length of the name given
  kBadErrorMask,      // value = the mask
  kNoSocketCan,       // sys_errno (EAFNOSUPPORT, EPROTONOSUPPORT)
  kSocketFailed,      // sys_errno
  kNoSuchInterface,
  kInterfaceIndexFailed,  // sys_errno of SIOCGIFINDEX
  kInterfaceDown,
  kOptionFailed,  // option, sys_errno of setsockopt
  kNotCanInterface,
  kBindFailed,        // sys_errno
  kNotOpen,           // call: the call made before a successful open (also recorded by send())
  kTooManyFilters,    // value = number of ids requested
  kFilterIdNot11Bit,  // value = the id
  // per cycle (send, receive): recorded, never thrown
  kSendInvalidFrame,  // value = id, value2 = DLC
  kSendFailed,        // sys_errno; 0 for a short write, value = bytes written
  kReceiveFailed,     // sys_errno
};

// The socket option a kOptionFailed is about.
enum class SocketCanOption : std::uint8_t {
  kNone = 0,
  kLoopback,         // CAN_RAW_LOOPBACK
  kReceiveOwn,       // CAN_RAW_RECV_OWN_MSGS
  kErrorFilter,      // CAN_RAW_ERR_FILTER
  kFilter,           // CAN_RAW_FILTER
  kTimestampNs,      // SO_TIMESTAMPNS
  kRxQueueOverflow,  // SO_RXQ_OVFL
  kSendBuffer,       // SO_SNDBUF
  kReceiveBuffer,    // SO_RCVBUF
};

// The call a kNotOpen is about.
enum class SocketCanCall : std::uint8_t { kNone = 0, kSetFilters, kAcceptAllIds, kSetErrorMask, kSend };

// Trivially copyable: the RT path stores it with plain assignments.
struct SocketCanError {
  SocketCanErrorKind kind = SocketCanErrorKind::kNone;
  SocketCanOption option = SocketCanOption::kNone;
  SocketCanCall call = SocketCanCall::kNone;
  int sys_errno = 0;
  std::uint32_t value = 0;
  std::uint32_t value2 = 0;
  friend bool operator==(const SocketCanError&, const SocketCanError&) = default;
};

// The name of the option as the kernel headers spell it ("CAN_RAW_FILTER"); "" for kNone.
[[nodiscard]] const char* socketcan_option_name(SocketCanOption option);
// The text of `error` on `interface`: names the interface, the cause and (for a missing or down interface)
// the command that mends it. Allocates: not for the RT thread.
[[nodiscard]] std::string describe(const SocketCanError& error, std::string_view interface);

// Thrown by the set-up calls of SocketCanBus; what() is describe(error(), interface).
class SocketCanSetupError : public std::runtime_error {
 public:
  SocketCanSetupError(const SocketCanError& error, std::string_view interface)
      : std::runtime_error(describe(error, interface)), error_(error) {}
  [[nodiscard]] const SocketCanError& error() const noexcept { return error_; }

 private:
  SocketCanError error_;
};

}  // namespace bikesim::can
