// SocketCanBus on a real kernel CAN stack: vcan0 in the QEMU guest (ctest vcan.test_socketcan_vcan,
// tests/vm/). Frames on vcan are delivered in order through the kernel's receive path, so "nothing else
// arrived" is checked by sending a marker frame last and seeing it first.
#include <doctest/doctest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <ctime>
#include <new>
#include <string>
#include <vector>

#include "bikesim/can/socketcan_bus.hpp"
#include "socketcan_setup_error.hpp"

using namespace bikesim::can;
using bikesim::can::testing::says;
using bikesim::can::testing::setup_error_of;

// Counts every operator new of this program, to check that send() and receive() never allocate.
namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr const char* kInterface = "vcan0";

std::uint64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000ull + static_cast<std::uint64_t>(t.tv_nsec);
}

CanFrame frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t first = 0) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (std::uint8_t i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(first + i);
  return f;
}

// Waits (outside any RT loop: this is the test) until `bus` returns a data frame or `timeout_ms` passes.
bool receive_within(SocketCanBus& bus, CanFrame& out, int timeout_ms) {
  const std::uint64_t deadline = monotonic_ns() + static_cast<std::uint64_t>(timeout_ms) * 1'000'000ull;
  for (;;) {
    if (bus.receive(out)) return true;
    const std::uint64_t now = monotonic_ns();
    if (now >= deadline) return false;
    pollfd p{bus.fd(), POLLIN, 0};
    ::poll(&p, 1, static_cast<int>((deadline - now) / 1'000'000ull) + 1);
  }
}

// A plain raw socket to put frames on the bus that CanBus cannot express (error frames, raw DLC > 8, 29-bit
// ids).
class RawPeer {
 public:
  explicit RawPeer(const char* interface) {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    REQUIRE(fd_ >= 0);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(interface));
    REQUIRE(addr.can_ifindex > 0);
    REQUIRE(::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  }
  ~RawPeer() { ::close(fd_); }
  RawPeer(const RawPeer&) = delete;
  RawPeer& operator=(const RawPeer&) = delete;
  void send(const can_frame& f) { REQUIRE(::write(fd_, &f, sizeof f) == static_cast<ssize_t>(sizeof f)); }

 private:
  int fd_ = -1;
};

// A raw frame for RawPeer: `can_id` with its flag bits (CAN_EFF_FLAG, CAN_ERR_FLAG), `len` data bytes, all
// zero.
can_frame raw_frame(canid_t can_id, std::uint8_t len) {
  can_frame f{};
  f.can_id = can_id;
  f.len = len;
  return f;
}

// Two buses open on vcan0: one sends, the other receives (a socket does not receive its own frames).
struct BusPair {
  SocketCanBus tx;
  SocketCanBus rx;
  BusPair() {
    REQUIRE_NOTHROW(tx.open(kInterface));
    REQUIRE_NOTHROW(rx.open(kInterface));
  }
};

int sh(const std::string& command) { return std::system(command.c_str()); }

}  // namespace

TEST_CASE("a frame sent on vcan0 by one bus is received by another, with its content") {
  BusPair buses;
  auto& [a, b] = buses;
  CHECK(a.interface_name() == kInterface);

  CHECK(a.send(frame(0x181, 8, 10)) == SendResult::kSent);
  CanFrame rtr = frame(0x701, 0);
  rtr.rtr = true;
  CHECK(a.send(rtr) == SendResult::kSent);
  CHECK(a.stats().frames_sent == 2);

  CanFrame got;
  REQUIRE(receive_within(b, got, 1000));
  CHECK(got.id == 0x181);
  CHECK(got.dlc == 8);
  CHECK_FALSE(got.rtr);
  CHECK(got.data[0] == 10);
  CHECK(got.data[7] == 17);
  REQUIRE(receive_within(b, got, 1000));
  CHECK(got.id == 0x701);
  CHECK(got.rtr);
  CHECK(b.stats().frames_received == 2);
  // Loopback is on by default, but a socket does not receive its own frames unless asked to.
  CHECK_FALSE(receive_within(a, got, 50));
}

TEST_CASE("receive_own_messages delivers the socket's own frames") {
  SocketCanOptions options;
  options.receive_own_messages = true;
  SocketCanBus a;
  REQUIRE_NOTHROW(a.open(kInterface, options));
  CHECK(a.send(frame(0x222, 2)) == SendResult::kSent);
  CanFrame got;
  REQUIRE(receive_within(a, got, 1000));
  CHECK(got.id == 0x222);
}

TEST_CASE("kernel receive filters deliver only the listed ids") {
  BusPair buses;
  auto& [tx, rx] = buses;
  const std::uint32_t ids[] = {0x181, 0x281};
  REQUIRE_NOTHROW(rx.set_filters(ids));

  RawPeer peer(kInterface);
  can_frame extended = raw_frame(0x181 | CAN_EFF_FLAG, 1);  // same low bits, but a 29-bit id: must not pass
  peer.send(extended);
  CHECK(tx.send(frame(0x182, 1)) == SendResult::kSent);
  CHECK(tx.send(frame(0x080, 1)) == SendResult::kSent);
  CHECK(tx.send(frame(0x281, 1, 0x28)) == SendResult::kSent);  // the marker, sent last
  CHECK(tx.send(frame(0x181, 1, 0x18)) == SendResult::kSent);

  CanFrame got;
  REQUIRE(receive_within(rx, got, 1000));
  CHECK(got.id == 0x281);
  REQUIRE(receive_within(rx, got, 1000));
  CHECK(got.id == 0x181);
  CHECK_FALSE(receive_within(rx, got, 100));
  CHECK(rx.stats().rx_extended_id == 0);  // filtered in the kernel, never reached user space

  SUBCASE("an empty list delivers no data frames; accept_all_ids() all again") {
    REQUIRE_NOTHROW(rx.set_filters({}));
    CHECK(tx.send(frame(0x181, 1)) == SendResult::kSent);
    CHECK_FALSE(receive_within(rx, got, 100));
    REQUIRE_NOTHROW(rx.accept_all_ids());
    peer.send(extended);  // now reaches user space: counted and dropped
    CHECK(tx.send(frame(0x555, 1)) == SendResult::kSent);
    REQUIRE(receive_within(rx, got, 1000));
    CHECK(got.id == 0x555);
    CHECK(rx.stats().rx_extended_id == 1);
  }
  SUBCASE("invalid filter lists are refused with a reason and leave the filters as they were") {
    const std::uint32_t bad[] = {0x181, 0x800};
    const auto bad_id = setup_error_of([&] { rx.set_filters(bad); });
    REQUIRE(bad_id);
    CHECK(bad_id->error().kind == SocketCanErrorKind::kFilterIdNot11Bit);
    CHECK(says(bad_id, "2048"));
    std::vector<std::uint32_t> many(SocketCanBus::kMaxFilters + 1, 0x181);
    const auto too_many = setup_error_of([&] { rx.set_filters(many); });
    CHECK(says(too_many, "at most"));
    CHECK(rx.is_open());
    CHECK(tx.send(frame(0x181, 1)) == SendResult::kSent);
    REQUIRE(receive_within(rx, got, 1000));
    CHECK(got.id == 0x181);
  }
}

TEST_CASE("receive timestamps are kernel stamps on CLOCK_MONOTONIC, non-zero and monotonic") {
  BusPair buses;
  auto& [tx, rx] = buses;
  constexpr int kFrames = 20;
  const std::uint64_t before = monotonic_ns();
  for (int i = 0; i < kFrames; ++i)
    REQUIRE(tx.send(frame(0x100, 1, static_cast<std::uint8_t>(i))) == SendResult::kSent);
  std::uint64_t previous = 0;
  for (int i = 0; i < kFrames; ++i) {
    CanFrame got;
    REQUIRE(receive_within(rx, got, 1000));
    CHECK(got.data[0] == i);
    CHECK(got.timestamp_ns > 0);
    CHECK(got.timestamp_ns >= previous);
    previous = got.timestamp_ns;
  }
  const std::uint64_t after = monotonic_ns();
  // Same clock domain as CLOCK_MONOTONIC: the stamps lie between the sends and the last read (1 ms slack for
  // the realtime-to-monotonic conversion; this is a clock-domain check, not a latency assertion).
  constexpr std::uint64_t kSlack = 1'000'000;
  CHECK(previous + kSlack >= before);
  CHECK(previous <= after + kSlack);
  CHECK(rx.stats().rx_without_kernel_timestamp == 0);
}

TEST_CASE("error frames on the bus are decoded and counted, and the error mask selects them") {
  SocketCanBus rx;
  REQUIRE_NOTHROW(rx.open(kInterface));
  RawPeer peer(kInterface);

  // vcan delivers an error-flagged frame from user space like a controller's error frame.
  can_frame passive = raw_frame(CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_DLC);
  passive.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  passive.data[6] = 128;
  peer.send(passive);
  can_frame bus_off = raw_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC);
  peer.send(bus_off);
  can_frame marker = raw_frame(0x123, 0);
  peer.send(marker);

  CanFrame got;
  REQUIRE(receive_within(rx, got, 1000));
  CHECK(got.id == 0x123);  // error frames are consumed, not returned
  CHECK(rx.errors().error_frames == 2);
  CHECK(rx.errors().error_passive == 1);
  CHECK(rx.errors().bus_off == 1);
  CHECK(rx.bus_state() == BusState::kBusOff);
  CHECK(rx.last_error_frame().bus_off);

  can_frame restarted = raw_frame(CAN_ERR_FLAG | CAN_ERR_RESTARTED, CAN_ERR_DLC);
  peer.send(restarted);
  peer.send(marker);
  REQUIRE(receive_within(rx, got, 1000));
  CHECK(rx.errors().controller_restarted == 1);
  CHECK(rx.bus_state() == BusState::kErrorActive);

  SUBCASE("a mask without CAN_ERR_BUSOFF drops bus-off frames in the kernel") {
    REQUIRE_NOTHROW(rx.set_error_mask(CAN_ERR_CRTL));
    peer.send(bus_off);
    peer.send(passive);
    peer.send(marker);
    REQUIRE(receive_within(rx, got, 1000));
    CHECK(rx.errors().bus_off == 1);        // unchanged
    CHECK(rx.errors().error_passive == 2);  // CAN_ERR_CRTL passes
  }
  SUBCASE("mask 0 delivers no error frames; bits outside CAN_ERR_MASK are refused") {
    REQUIRE_NOTHROW(rx.set_error_mask(0));
    peer.send(bus_off);
    peer.send(marker);
    REQUIRE(receive_within(rx, got, 1000));
    CHECK(rx.errors().error_frames == 3);
    const auto refused = setup_error_of([&] { rx.set_error_mask(CAN_ERR_FLAG); });
    CHECK(says(refused, "CAN_ERR_MASK"));
  }
}

TEST_CASE("a received frame with a DLC above 8 is counted and dropped") {
  SocketCanBus rx;
  REQUIRE_NOTHROW(rx.open(kInterface));
  RawPeer peer(kInterface);
  can_frame bad = raw_frame(0x181, 8);
  bad.len8_dlc = 12;  // DLC 12 on the wire, 8 data bytes (how SocketCAN reports DLC 9..15 of classic CAN)
  peer.send(bad);
  can_frame good = raw_frame(0x182, 2);
  peer.send(good);
  CanFrame got;
  REQUIRE(receive_within(rx, got, 1000));
  CHECK(got.id == 0x182);
  CHECK(rx.stats().rx_invalid_dlc == 1);
  CHECK(rx.stats().frames_received == 1);
}

TEST_CASE("frames the bus cannot carry are refused with kError") {
  SocketCanBus a;
  REQUIRE_NOTHROW(a.open(kInterface));
  CHECK(a.send(frame(0x800, 1)) == SendResult::kError);
  CanFrame long_frame = frame(0x100, 8);
  long_frame.dlc = 9;
  CHECK(a.send(long_frame) == SendResult::kError);
  CHECK(a.stats().send_errors == 2);
  CHECK(a.last_io_error().kind == SocketCanErrorKind::kSendInvalidFrame);
  CHECK(a.last_io_error().value2 == 9);  // the DLC of the last one
  CHECK(a.errors().tx_queue_full == 0);
}

TEST_CASE("a full transmit queue returns kQueueFull at once and is counted") {
  // vcan itself never refuses a frame (it loops it back synchronously), so give a second vcan a token-bucket
  // qdisc of 200 bytes at 10 kbit/s: the queue then fills like a real controller's tx queue when the bus is
  // busy, and the kernel refuses further frames with ENOBUFS.
  REQUIRE(sh("ip link add dev vcanq0 type vcan && ip link set up vcanq0 && "
             "tc qdisc replace dev vcanq0 root tbf rate 10kbit burst 1000 limit 200") == 0);
  SocketCanBus tx;
  REQUIRE_NOTHROW(tx.open("vcanq0"));
  constexpr int kAttempts = 200;
  int sent = 0;
  int full = 0;
  for (int i = 0; i < kAttempts; ++i) {
    switch (tx.send(frame(0x180, 8))) {
      case SendResult::kSent: ++sent; break;
      case SendResult::kQueueFull: ++full; break;
      case SendResult::kError: FAIL("send failed with kError"); break;
    }
  }
  CHECK(full > 0);
  CHECK(sent > 0);
  CHECK(sent + full == kAttempts);
  CHECK(tx.errors().tx_queue_full == static_cast<std::uint64_t>(full));
  CHECK(tx.stats().frames_sent == static_cast<std::uint64_t>(sent));
  CHECK(sh("ip link del dev vcanq0") == 0);
}

TEST_CASE("frames the kernel drops for a full receive buffer are counted through SO_RXQ_OVFL") {
  SocketCanOptions small;
  small.receive_buffer_bytes = 1;  // the kernel raises it to its minimum (a few frames)
  SocketCanBus rx;
  SocketCanBus tx;
  REQUIRE_NOTHROW(rx.open(kInterface, small));
  REQUIRE_NOTHROW(tx.open(kInterface));
  constexpr int kFlood = 500;
  int sent = 0;
  for (int i = 0; i < kFlood; ++i)
    if (tx.send(frame(0x300, 8)) == SendResult::kSent) ++sent;
  CanFrame got;
  int received = 0;
  while (receive_within(rx, got, 200)) ++received;
  // The drop count travels with the next queued frame: send one more now that the buffer is empty.
  REQUIRE(tx.send(frame(0x301, 1)) == SendResult::kSent);
  REQUIRE(receive_within(rx, got, 1000));
  CHECK(got.id == 0x301);
  ++received;
  ++sent;
  CHECK(rx.errors().rx_overflow > 0);
  CHECK(static_cast<std::uint64_t>(received) + rx.errors().rx_overflow == static_cast<std::uint64_t>(sent));
}

TEST_CASE("open names the interface and says what is wrong") {
  SocketCanBus bus;
  const auto missing = setup_error_of([&] { bus.open("vcan9"); });
  REQUIRE(missing);
  CHECK(missing->error().kind == SocketCanErrorKind::kNoSuchInterface);
  CHECK(says(missing, "'vcan9' does not exist"));
  const auto not_can = setup_error_of([&] { bus.open("lo"); });
  REQUIRE(not_can);
  CHECK(not_can->error().kind == SocketCanErrorKind::kNotCanInterface);
  CHECK(says(not_can, "'lo' is not a CAN interface"));
  REQUIRE(sh("ip link add dev vcand0 type vcan") == 0);
  const auto down = setup_error_of([&] { bus.open("vcand0"); });
  CHECK(says(down, "'vcand0' is down"));
  CHECK(sh("ip link del dev vcand0") == 0);
  CHECK_FALSE(bus.is_open());
  // After a failure the same object opens fine.
  REQUIRE_NOTHROW(bus.open(kInterface));
  CHECK(bus.is_open());
}

TEST_CASE("send and receive do not allocate (data, error and invalid frames, empty queue)") {
  BusPair buses;
  auto& [tx, rx] = buses;
  RawPeer peer(kInterface);
  can_frame bus_off = raw_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC);
  can_frame bad_dlc = raw_frame(0x181, 8);
  bad_dlc.len8_dlc = 15;
  peer.send(bus_off);
  peer.send(bad_dlc);

  const CanFrame data = frame(0x181, 8);
  CanFrame got;
  int received = 0;
  const std::uint64_t before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    if (tx.send(data) != SendResult::kSent) break;
    if (receive_within(rx, got, 1000)) ++received;  // poll() between attempts: no allocation either
  }
  (void)tx.send(frame(0x900, 1));  // refused (kError) path
  while (rx.receive(got)) ++received;
  const std::uint64_t after = g_allocations.load();
  CHECK(after == before);
  CHECK(received == 100);  // the loop really exercised the paths
  CHECK(rx.errors().bus_off == 1);
  CHECK(rx.stats().rx_invalid_dlc == 1);
}

TEST_CASE("an interface going down is reported as kError and a receive error, and recovers when up again") {
  REQUIRE(sh("ip link add dev vcanx0 type vcan && ip link set up vcanx0") == 0);
  SocketCanBus bus;
  REQUIRE_NOTHROW(bus.open("vcanx0"));
  CHECK(bus.send(frame(0x181, 1)) == SendResult::kSent);
  REQUIRE(sh("ip link set down vcanx0") == 0);
  CanFrame got;
  CHECK_FALSE(bus.receive(got));
  CHECK(bus.stats().receive_errors == 1);  // the socket's pending ENETDOWN
  CHECK(bus.last_io_error().kind == SocketCanErrorKind::kReceiveFailed);
  CHECK(bus.last_io_error().sys_errno == ENETDOWN);
  CHECK(bus.send(frame(0x181, 1)) == SendResult::kError);
  CHECK(bus.stats().send_errors == 1);
  CHECK(bus.last_io_error().kind == SocketCanErrorKind::kSendFailed);
  CHECK(bus.last_io_error().sys_errno == ENETDOWN);
  CHECK(bus.errors().tx_queue_full == 0);  // a down interface is not a full queue
  REQUIRE(sh("ip link set up vcanx0") == 0);
  CHECK(bus.send(frame(0x181, 1)) == SendResult::kSent);
  CHECK(sh("ip link del dev vcanx0") == 0);
}
