#include "bikesim/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>

#include "bikesim/can/socketcan_frame.hpp"

namespace bikesim::can {

namespace {

std::uint64_t to_ns(const timespec& t) {
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000ull + static_cast<std::uint64_t>(t.tv_nsec);
}

std::uint64_t monotonic_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return to_ns(t);
}

std::uint64_t realtime_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return to_ns(t);
}

}  // namespace

SocketCanBus::~SocketCanBus() { close(); }

// SO_TIMESTAMPNS stamps are CLOCK_REALTIME; the project's times are CLOCK_MONOTONIC (CanFrame::timestamp_ns).
// The offset between the clocks is measured with a monotonic-realtime-monotonic sandwich (the tightest of 8,
// so a preemption between the reads does not enter it) and kept, so that stamps stay in order; it is
// re-measured every kClockOffsetRefreshFrames frames and when a stamp converts to the future or to more than
// a second ago (the realtime clock may have been stepped; re-measuring changes nothing otherwise).
void SocketCanBus::measure_clock_offset() {
  std::uint64_t best_window = ~0ull;
  for (int i = 0; i < 8; ++i) {
    const std::uint64_t before = monotonic_now_ns();
    const std::uint64_t real = realtime_now_ns();
    const std::uint64_t after = monotonic_now_ns();
    if (after - before < best_window) {
      best_window = after - before;
      realtime_minus_monotonic_ns_ = static_cast<std::int64_t>(real - (before + (after - before) / 2));
    }
  }
  frames_since_offset_ = 0;
}

std::uint64_t SocketCanBus::to_monotonic_ns(const timespec& stamp) {
  if (++frames_since_offset_ >= kClockOffsetRefreshFrames) measure_clock_offset();
  constexpr std::int64_t kFutureTolerance_ns = 1'000'000;
  constexpr std::int64_t kImplausibleAge_ns = 1'000'000'000;
  const auto now = static_cast<std::int64_t>(monotonic_now_ns());
  auto mono = static_cast<std::int64_t>(to_ns(stamp)) - realtime_minus_monotonic_ns_;
  if (mono > now + kFutureTolerance_ns || now - mono > kImplausibleAge_ns) {
    measure_clock_offset();
    mono = static_cast<std::int64_t>(to_ns(stamp)) - realtime_minus_monotonic_ns_;
  }
  if (mono > now) mono = now;  // never from the future
  return mono > 0 ? static_cast<std::uint64_t>(mono) : static_cast<std::uint64_t>(now);
}

void SocketCanBus::fail(const SocketCanError& error) const { throw SocketCanSetupError(error, interface_); }

void SocketCanBus::require_open(SocketCanCall call) const {
  if (fd_ < 0) fail({.kind = SocketCanErrorKind::kNotOpen, .call = call});
}

void SocketCanBus::set_option(int level, int name, const void* value, unsigned size,
                              SocketCanOption option) const {
  if (setsockopt(fd_, level, name, value, size) == 0) return;
  fail({.kind = SocketCanErrorKind::kOptionFailed, .option = option, .sys_errno = errno});
}

void SocketCanBus::open(std::string_view interface, const SocketCanOptions& options) {
  close();
  interface_ = std::string(interface);
  last_io_error_ = {};
  errors_ = {};
  stats_ = {};
  bus_state_ = BusState::kErrorActive;
  last_error_frame_ = {};
  last_drop_count_ = 0;
  measure_clock_offset();
  try {
    open_socket(options);
  } catch (const SocketCanSetupError&) {
    close();
    throw;
  }
}

void SocketCanBus::open_socket(const SocketCanOptions& options) {
  using K = SocketCanErrorKind;
  if (interface_.empty() || interface_.size() >= IFNAMSIZ)
    fail({.kind = K::kBadInterfaceName, .value = static_cast<std::uint32_t>(interface_.size())});
  if ((options.error_mask & ~CAN_ERR_MASK) != 0)
    fail({.kind = K::kBadErrorMask, .value = options.error_mask});

  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    fail({.kind = (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) ? K::kNoSocketCan : K::kSocketFailed,
          .sys_errno = err});
  }
  const int index = interface_index();
  set_options(options);

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = index;
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
    const int err = errno;
    fail({.kind = err == ENODEV ? K::kNotCanInterface : K::kBindFailed, .sys_errno = err});
  }
}

// The interface's index; it must exist and be up.
int SocketCanBus::interface_index() const {
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface_.data(), interface_.size());
  if (ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    fail({.kind = err == ENODEV ? SocketCanErrorKind::kNoSuchInterface
                                : SocketCanErrorKind::kInterfaceIndexFailed,
          .sys_errno = err});
  }
  const int index = ifr.ifr_ifindex;
  if (ioctl(fd_, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0)
    fail({.kind = SocketCanErrorKind::kInterfaceDown});
  return index;
}

void SocketCanBus::set_options(const SocketCanOptions& options) const {
  using O = SocketCanOption;
  const int loopback = options.loopback ? 1 : 0;
  const int own = options.receive_own_messages ? 1 : 0;
  const int one = 1;
  const can_err_mask_t mask = options.error_mask;
  set_option(SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof loopback, O::kLoopback);
  set_option(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own, O::kReceiveOwn);
  set_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask, O::kErrorFilter);
  set_option(SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one, O::kTimestampNs);
  set_option(SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one, O::kRxQueueOverflow);
  if (options.send_buffer_bytes > 0)
    set_option(SOL_SOCKET, SO_SNDBUF, &options.send_buffer_bytes, sizeof(int), O::kSendBuffer);
  if (options.receive_buffer_bytes > 0)
    set_option(SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof(int), O::kReceiveBuffer);
}

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SocketCanBus::set_filters(std::span<const std::uint32_t> ids) {
  require_open(SocketCanCall::kSetFilters);
  if (ids.size() > kMaxFilters)
    fail({.kind = SocketCanErrorKind::kTooManyFilters, .value = static_cast<std::uint32_t>(ids.size())});
  std::array<can_filter, kMaxFilters> filters{};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] > CAN_SFF_MASK) fail({.kind = SocketCanErrorKind::kFilterIdNot11Bit, .value = ids[i]});
    // Exact 11-bit id; data and remote frames; the EFF bit in the mask excludes 29-bit frames.
    filters[i].can_id = ids[i];
    filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG;
  }
  set_option(SOL_CAN_RAW, CAN_RAW_FILTER, ids.empty() ? nullptr : filters.data(),
             static_cast<unsigned>(ids.size() * sizeof(can_filter)), SocketCanOption::kFilter);
}

void SocketCanBus::accept_all_ids() {
  require_open(SocketCanCall::kAcceptAllIds);
  const can_filter all{0, 0};  // mask 0: every id (the kernel's default filter)
  set_option(SOL_CAN_RAW, CAN_RAW_FILTER, &all, sizeof all, SocketCanOption::kFilter);
}

void SocketCanBus::set_error_mask(std::uint32_t mask) {
  require_open(SocketCanCall::kSetErrorMask);
  if ((mask & ~CAN_ERR_MASK) != 0) fail({.kind = SocketCanErrorKind::kBadErrorMask, .value = mask});
  const can_err_mask_t value = mask;
  set_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &value, sizeof value, SocketCanOption::kErrorFilter);
}

SendResult SocketCanBus::send_failed(const SocketCanError& error) noexcept {
  ++stats_.send_errors;
  last_io_error_ = error;
  return SendResult::kError;
}

SendResult SocketCanBus::send(const CanFrame& frame) noexcept {
  if (fd_ < 0) return send_failed({.kind = SocketCanErrorKind::kNotOpen, .call = SocketCanCall::kSend});
  can_frame raw{};
  if (!to_kernel_frame(frame, raw))
    return send_failed(
        {.kind = SocketCanErrorKind::kSendInvalidFrame, .value = frame.id, .value2 = frame.dlc});
  const ssize_t n = ::send(fd_, &raw, sizeof raw, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof raw)) {
    ++stats_.frames_sent;
    return SendResult::kSent;
  }
  const int err = n < 0 ? errno : 0;
  if (err == ENOBUFS || err == EAGAIN) {
    ++errors_.tx_queue_full;
    return SendResult::kQueueFull;
  }
  return send_failed(
      {.kind = SocketCanErrorKind::kSendFailed, .sys_errno = err, .value = static_cast<std::uint32_t>(n)});
}

bool SocketCanBus::receive(CanFrame& out) noexcept {
  if (fd_ < 0) return false;
  for (int attempt = 0; attempt < kMaxFramesPerReceive; ++attempt) {
    can_frame raw{};
    iovec iov{&raw, sizeof raw};
    alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
        control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err != EAGAIN && err != EWOULDBLOCK && err != EINTR) {  // e.g. ENETDOWN
        ++stats_.receive_errors;
        last_io_error_ = {.kind = SocketCanErrorKind::kReceiveFailed, .sys_errno = err};
      }
      return false;
    }

    const timespec* stamp = nullptr;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMPNS) {
        stamp = reinterpret_cast<const timespec*>(CMSG_DATA(c));
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        errors_.rx_overflow += drops - last_drop_count_;  // unsigned: wraps correctly
        last_drop_count_ = drops;
      }
    }
    if (n != static_cast<ssize_t>(sizeof raw) || (msg.msg_flags & MSG_TRUNC) != 0) {
      ++stats_.rx_malformed;
      continue;
    }
    switch (from_kernel_frame(raw, out)) {
      case RxFrameKind::kData:
        if (stamp != nullptr) {
          out.timestamp_ns = to_monotonic_ns(*stamp);
        } else {
          out.timestamp_ns = monotonic_now_ns();
          ++stats_.rx_without_kernel_timestamp;
        }
        ++stats_.frames_received;
        return true;
      case RxFrameKind::kError:
        if (const auto info = decode_error_frame(raw)) {
          count_error_frame(*info, errors_);
          bus_state_ = next_bus_state(bus_state_, *info);
          last_error_frame_ = *info;
        }
        break;
      case RxFrameKind::kInvalidDlc: ++stats_.rx_invalid_dlc; break;
      case RxFrameKind::kExtendedId: ++stats_.rx_extended_id; break;
    }
  }
  return false;
}

}  // namespace bikesim::can
