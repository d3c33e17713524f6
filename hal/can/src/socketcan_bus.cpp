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

std::string errno_text(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }

}  // namespace

SocketCanBus::~SocketCanBus() { close(); }

// SO_TIMESTAMPNS stamps are CLOCK_REALTIME; the project's times are CLOCK_MONOTONIC (CanFrame::timestamp_ns).
// The offset between the clocks is measured with a monotonic-realtime-monotonic sandwich (the tightest of 8, so a
// preemption between the reads does not enter it) and kept, so that stamps stay in order; it is re-measured every
// kClockOffsetRefreshFrames frames and when a stamp converts to the future or to more than a second ago (the
// realtime clock may have been stepped; re-measuring changes nothing otherwise).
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

bool SocketCanBus::fail(std::string message) {
  error_ = std::move(message);
  close();
  return false;
}

bool SocketCanBus::set_option(int level, int name, const void* value, unsigned size, const char* what) {
  if (setsockopt(fd_, level, name, value, size) == 0) return true;
  error_ = "CAN interface '" + interface_ + "': setsockopt " + what + " failed: " + errno_text(errno);
  return false;
}

bool SocketCanBus::open(std::string_view interface, const SocketCanOptions& options) {
  close();
  interface_ = std::string(interface);
  error_.clear();
  errors_ = {};
  stats_ = {};
  bus_state_ = BusState::kErrorActive;
  last_error_frame_ = {};
  last_drop_count_ = 0;
  measure_clock_offset();

  const std::string name = "CAN interface '" + interface_ + "'";
  if (interface_.empty() || interface_.size() >= IFNAMSIZ)
    return fail(name + ": an interface name has 1 to " + std::to_string(IFNAMSIZ - 1) + " characters");
  if ((options.error_mask & ~CAN_ERR_MASK) != 0)
    return fail(name + ": error mask has bits outside CAN_ERR_MASK (0x1FFFFFFF)");

  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT)
      return fail(name + ": this kernel has no SocketCAN (PF_CAN) support; run the test in the VM harness "
                         "(tests/vm/run-in-vm) or load the can and can_raw modules");
    return fail(name + ": socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + errno_text(err));
  }

  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface_.data(), interface_.size());
  if (ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    if (err == ENODEV)
      return fail(name + " does not exist (list them with 'ip link show'; a virtual one is made with "
                         "'ip link add dev " + interface_ + " type vcan && ip link set up " + interface_ + "')");
    return fail(name + ": SIOCGIFINDEX failed: " + errno_text(err));
  }
  const int index = ifr.ifr_ifindex;
  if (ioctl(fd_, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0)
    return fail(name + " is down (bring it up with 'ip link set up " + interface_ +
                "', for a real controller with its bitrate: 'ip link set " + interface_ +
                " up type can bitrate 1000000')");

  const int loopback = options.loopback ? 1 : 0;
  const int own = options.receive_own_messages ? 1 : 0;
  const int one = 1;
  const can_err_mask_t mask = options.error_mask;
  if (!set_option(SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof loopback, "CAN_RAW_LOOPBACK") ||
      !set_option(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own, "CAN_RAW_RECV_OWN_MSGS") ||
      !set_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask, "CAN_RAW_ERR_FILTER") ||
      !set_option(SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one, "SO_TIMESTAMPNS") ||
      !set_option(SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one, "SO_RXQ_OVFL"))
    return fail(error_);
  if (options.send_buffer_bytes > 0 &&
      !set_option(SOL_SOCKET, SO_SNDBUF, &options.send_buffer_bytes, sizeof(int), "SO_SNDBUF"))
    return fail(error_);
  if (options.receive_buffer_bytes > 0 &&
      !set_option(SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof(int), "SO_RCVBUF"))
    return fail(error_);

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = index;
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
    const int err = errno;
    if (err == ENODEV) return fail(name + " is not a CAN interface (its link type is not 'can')");
    return fail(name + ": bind failed: " + errno_text(err));
  }
  return true;
}

void SocketCanBus::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SocketCanBus::set_filters(std::span<const std::uint32_t> ids) {
  const std::string name = "CAN interface '" + interface_ + "'";
  if (fd_ < 0) {
    error_ = name + ": set_filters before a successful open";
    return false;
  }
  if (ids.size() > kMaxFilters) {
    error_ = name + ": " + std::to_string(ids.size()) + " receive filters requested, at most " +
             std::to_string(kMaxFilters) + " allowed";
    return false;
  }
  std::array<can_filter, kMaxFilters> filters{};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] > CAN_SFF_MASK) {
      error_ = name + ": receive filter id " + std::to_string(ids[i]) + " is not an 11-bit id (0..2047)";
      return false;
    }
    // Exact 11-bit id; data and remote frames; the EFF bit in the mask excludes 29-bit frames.
    filters[i].can_id = ids[i];
    filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG;
  }
  return set_option(SOL_CAN_RAW, CAN_RAW_FILTER, ids.empty() ? nullptr : filters.data(),
                    static_cast<unsigned>(ids.size() * sizeof(can_filter)), "CAN_RAW_FILTER");
}

bool SocketCanBus::accept_all_ids() {
  if (fd_ < 0) {
    error_ = "CAN interface '" + interface_ + "': accept_all_ids before a successful open";
    return false;
  }
  const can_filter all{0, 0};  // mask 0: every id (the kernel's default filter)
  return set_option(SOL_CAN_RAW, CAN_RAW_FILTER, &all, sizeof all, "CAN_RAW_FILTER");
}

bool SocketCanBus::set_error_mask(std::uint32_t mask) {
  if (fd_ < 0) {
    error_ = "CAN interface '" + interface_ + "': set_error_mask before a successful open";
    return false;
  }
  if ((mask & ~CAN_ERR_MASK) != 0) {
    error_ = "CAN interface '" + interface_ + "': error mask has bits outside CAN_ERR_MASK (0x1FFFFFFF)";
    return false;
  }
  const can_err_mask_t value = mask;
  return set_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &value, sizeof value, "CAN_RAW_ERR_FILTER");
}

SendResult SocketCanBus::send(const CanFrame& frame) {
  can_frame raw{};
  if (fd_ < 0 || !to_kernel_frame(frame, raw)) {
    ++stats_.send_errors;
    return SendResult::kError;
  }
  const ssize_t n = ::send(fd_, &raw, sizeof raw, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof raw)) {
    ++stats_.frames_sent;
    return SendResult::kSent;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
    ++errors_.tx_queue_full;
    return SendResult::kQueueFull;
  }
  ++stats_.send_errors;
  return SendResult::kError;
}

bool SocketCanBus::receive(CanFrame& out) {
  if (fd_ < 0) return false;
  for (int attempt = 0; attempt < kMaxFramesPerReceive; ++attempt) {
    can_frame raw{};
    iovec iov{&raw, sizeof raw};
    alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))> control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) ++stats_.receive_errors;  // e.g. ENETDOWN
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
