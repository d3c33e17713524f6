#pragma once
// CanBus on a Linux SocketCAN raw socket (vcan0, can0; see tests/vm/README.md for testing on vcan).
// Set-up calls (open, set_filters, accept_all_ids, set_error_mask, close) are not RT; they throw
// SocketCanSetupError. send() and receive() are RT-safe: one non-blocking syscall each, no allocation, no
// locks, no logging, no exceptions; a failure is counted and kept as numbers in last_io_error()
// (docs/design.md §12).
#include <time.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/can_error_decoder.hpp"
#include "bikesim/can/socketcan_error.hpp"

namespace bikesim::can {

struct SocketCanOptions {
  // CAN_ERR_* classes delivered as error frames (CAN_RAW_ERR_FILTER); default: all of them (CAN_ERR_MASK).
  std::uint32_t error_mask = 0x1FFFFFFFu;
  bool loopback = true;  // CAN_RAW_LOOPBACK: other sockets of this host see our frames (kernel default)
  bool receive_own_messages = false;  // CAN_RAW_RECV_OWN_MSGS: this socket also receives what it sent
  int send_buffer_bytes = 0;          // SO_SNDBUF; 0 keeps the kernel default
  int receive_buffer_bytes = 0;       // SO_RCVBUF; 0 keeps the kernel default
};

// Counters of this socket beyond the bus conditions of BusErrorCounters.
struct SocketCanStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;  // data frames returned by receive()
  std::uint64_t send_errors = 0;      // kError results (interface down, invalid frame, ...)
  std::uint64_t receive_errors = 0;   // recvmsg failures other than "nothing waiting" (e.g. ENETDOWN)
  std::uint64_t rx_invalid_dlc = 0;   // DLC above 8: dropped
  std::uint64_t rx_extended_id = 0;   // 29-bit frames: dropped (CANopen here uses 11-bit ids)
  std::uint64_t rx_malformed = 0;     // short or truncated reads: dropped
  std::uint64_t rx_without_kernel_timestamp = 0;  // stamped with CLOCK_MONOTONIC at read instead
};

class SocketCanBus final : public CanBus {
 public:
  // The kernel accepts up to CAN_RAW_FILTER_MAX (512); CANopen needs a handful.
  static constexpr std::size_t kMaxFilters = 64;

  SocketCanBus() = default;
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  // Opens a non-blocking CAN_RAW socket bound to `interface` (receiving every id until set_filters()).
  // Throws SocketCanSetupError naming the interface and the cause (no PF_CAN in this kernel, no such
  // interface, not a CAN interface, interface down, ...); the bus is then closed.
  void open(std::string_view interface, const SocketCanOptions& options = {});
  void close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }

  // Kernel receive filters: only data frames with exactly these 11-bit ids (0..0x7FF) are delivered; error
  // frames are not affected. An empty list delivers no data frames. Throws SocketCanSetupError (filters
  // unchanged, the bus stays open) on an invalid id, more than kMaxFilters ids, or before a successful
  // open().
  void set_filters(std::span<const std::uint32_t> ids);
  // Delivers every data frame again (the state after open()). Throws SocketCanSetupError.
  void accept_all_ids();
  // CAN_RAW_ERR_FILTER: which CAN_ERR_* classes arrive as error frames (0 = none). Throws
  // SocketCanSetupError.
  void set_error_mask(std::uint32_t mask);

  // RT. kSent; kQueueFull when the kernel's tx queue / socket buffer is full (ENOBUFS, EAGAIN: counted in
  // errors().tx_queue_full, never waited on); kError for an invalid frame or a failing interface (counted in
  // stats().send_errors, the cause kept in last_io_error()).
  SendResult send(const CanFrame& frame) noexcept override;
  // RT. The next data frame, stamped with the kernel's receive time (SO_TIMESTAMPNS, converted to
  // CLOCK_MONOTONIC). Hardware stamps (SO_TIMESTAMPING) are not used: a controller's clock is not
  // CLOCK_MONOTONIC and most CAN controllers have none; the kernel's software stamp is taken when the driver
  // hands the frame over. Error frames are decoded and counted; invalid frames counted and dropped; at most
  // kMaxFramesPerReceive frames are consumed per call so an error storm cannot hold the RT loop.
  // A recvmsg failure other than "nothing waiting" is counted in stats().receive_errors and kept in
  // last_io_error().
  bool receive(CanFrame& out) noexcept override;
  [[nodiscard]] const BusErrorCounters& errors() const override { return errors_; }

  static constexpr int kMaxFramesPerReceive = 32;

  [[nodiscard]] const SocketCanStats& stats() const { return stats_; }
  [[nodiscard]] BusState bus_state() const { return bus_state_; }
  [[nodiscard]] const ErrorFrameInfo& last_error_frame() const { return last_error_frame_; }
  // The last send()/receive() failure since open() (kind kNone if none); describe() makes its text off the RT
  // thread.
  [[nodiscard]] const SocketCanError& last_io_error() const { return last_io_error_; }
  [[nodiscard]] const std::string& interface_name() const { return interface_; }
  // For poll()/epoll() by callers that wait for frames outside the RT loop.
  [[nodiscard]] int fd() const { return fd_; }

 private:
  [[noreturn]] void fail(const SocketCanError& error) const;
  void require_open(SocketCanCall call) const;
  void open_socket(const SocketCanOptions& options);
  [[nodiscard]] int interface_index() const;
  void set_option(int level, int name, const void* value, unsigned size, SocketCanOption option) const;
  void set_options(const SocketCanOptions& options) const;
  SendResult send_failed(const SocketCanError& error) noexcept;
  void measure_clock_offset();
  std::uint64_t to_monotonic_ns(const timespec& realtime_stamp);

  static constexpr std::uint32_t kClockOffsetRefreshFrames = 4096;

  int fd_ = -1;
  std::string interface_;
  SocketCanError last_io_error_{};
  BusErrorCounters errors_{};
  SocketCanStats stats_{};
  BusState bus_state_ = BusState::kErrorActive;
  ErrorFrameInfo last_error_frame_{};
  std::uint32_t last_drop_count_ = 0;  // SO_RXQ_OVFL is cumulative per socket
  std::int64_t realtime_minus_monotonic_ns_ = 0;
  std::uint32_t frames_since_offset_ = 0;
};

}  // namespace bikesim::can
