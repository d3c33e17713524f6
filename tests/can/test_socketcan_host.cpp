// Host tests of the SocketCAN wrapper's pure parts (error-frame decoding, frame validation) and of open()'s
// error text on a kernel that may lack PF_CAN. The real-socket tests run on vcan0 in the VM
// (test_socketcan_vcan).
#include <doctest/doctest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include "bikesim/can/can_error_decoder.hpp"
#include "bikesim/can/socketcan_bus.hpp"
#include "bikesim/can/socketcan_frame.hpp"
#include "bikesim/can/socketcan_rig.hpp"
#include "socketcan_setup_error.hpp"

using namespace bikesim::can;
using bikesim::can::testing::says;
using bikesim::can::testing::setup_error_of;

namespace {
can_frame error_frame(std::uint32_t classes, std::initializer_list<std::pair<int, std::uint8_t>> bytes = {}) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  for (const auto& [i, v] : bytes) f.data[i] = v;
  return f;
}
}  // namespace

TEST_CASE("a data frame is not an error frame") {
  can_frame f{};
  f.can_id = 0x181;
  f.len = 8;
  CHECK_FALSE(decode_error_frame(f).has_value());
}

TEST_CASE("bus-off is decoded, counted and sets the bus state") {
  const auto info = decode_error_frame(error_frame(CAN_ERR_BUSOFF));
  REQUIRE(info.has_value());
  CHECK(info->bus_off);
  CHECK_FALSE(info->restarted);
  BusErrorCounters c;
  count_error_frame(*info, c);
  CHECK(c.bus_off == 1);
  CHECK(c.error_frames == 1);
  CHECK(c.error_passive == 0);
  CHECK(next_bus_state(BusState::kErrorActive, *info) == BusState::kBusOff);
  CHECK(describe_error_frame(*info).find("bus-off") != std::string::npos);
}

TEST_CASE("controller error passive / warning / back to active follow data[1]") {
  const auto passive = decode_error_frame(error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_TX_PASSIVE}}));
  const auto warning = decode_error_frame(error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_RX_WARNING}}));
  const auto active = decode_error_frame(error_frame(CAN_ERR_CRTL, {{1, CAN_ERR_CRTL_ACTIVE}}));
  REQUIRE(passive);
  REQUIRE(warning);
  REQUIRE(active);
  CHECK(passive->error_passive);
  CHECK_FALSE(passive->error_warning);
  CHECK(warning->error_warning);
  CHECK_FALSE(warning->error_passive);
  CHECK(active->back_to_error_active);
  BusErrorCounters c;
  count_error_frame(*passive, c);
  count_error_frame(*warning, c);
  CHECK(c.error_passive == 1);
  CHECK(c.error_warning == 1);
  CHECK(c.error_frames == 2);
  BusState s = BusState::kErrorActive;
  s = next_bus_state(s, *warning);
  CHECK(s == BusState::kErrorWarning);
  s = next_bus_state(s, *passive);
  CHECK(s == BusState::kErrorPassive);
  s = next_bus_state(s, *active);
  CHECK(s == BusState::kErrorActive);
}

TEST_CASE("controller restart after bus-off returns to error active and is counted") {
  const auto restarted = decode_error_frame(error_frame(CAN_ERR_RESTARTED));
  REQUIRE(restarted);
  BusErrorCounters c;
  count_error_frame(*restarted, c);
  CHECK(c.controller_restarted == 1);
  CHECK(next_bus_state(BusState::kBusOff, *restarted) == BusState::kErrorActive);
}

TEST_CASE("lost arbitration keeps the bit position") {
  const auto info = decode_error_frame(error_frame(CAN_ERR_LOSTARB, {{0, 7}}));
  REQUIRE(info);
  CHECK(info->lost_arbitration);
  CHECK(info->lost_arbitration_bit == 7);
  BusErrorCounters c;
  count_error_frame(*info, c);
  CHECK(c.lost_arbitration == 1);
  CHECK(next_bus_state(BusState::kErrorWarning, *info) == BusState::kErrorWarning);  // no state change
}

TEST_CASE("protocol violations, bus errors and missing ACKs count as protocol violations") {
  const auto prot = decode_error_frame(
      error_frame(CAN_ERR_PROT | CAN_ERR_BUSERROR,
                  {{2, CAN_ERR_PROT_STUFF | CAN_ERR_PROT_TX}, {3, CAN_ERR_PROT_LOC_CRC_SEQ}}));
  REQUIRE(prot);
  CHECK(prot->protocol_violation);
  CHECK(prot->protocol_type == (CAN_ERR_PROT_STUFF | CAN_ERR_PROT_TX));
  CHECK(prot->protocol_location == CAN_ERR_PROT_LOC_CRC_SEQ);
  const std::string text = describe_error_frame(*prot);
  CHECK(text.find("stuff") != std::string::npos);
  CHECK(text.find("0x08") != std::string::npos);
  const auto ack = decode_error_frame(error_frame(CAN_ERR_ACK));
  REQUIRE(ack);
  BusErrorCounters c;
  count_error_frame(*prot, c);
  count_error_frame(*ack, c);
  CHECK(c.protocol_violations == 2);
}

TEST_CASE("controller overflows count as rx overflow / tx queue full, error counters are read") {
  const auto info = decode_error_frame(
      error_frame(CAN_ERR_CRTL | CAN_ERR_CNT,
                  {{1, CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW}, {6, 130}, {7, 5}}));
  REQUIRE(info);
  CHECK(info->has_error_counters);
  CHECK(info->tx_error_counter == 130);
  CHECK(info->rx_error_counter == 5);
  BusErrorCounters c;
  count_error_frame(*info, c);
  CHECK(c.rx_overflow == 1);
  CHECK(c.tx_queue_full == 1);
  CHECK(describe_error_frame(*info).find("tec=130 rec=5") != std::string::npos);
}

TEST_CASE("a short error frame reads its missing bytes as unspecified") {
  can_frame f = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, {{1, CAN_ERR_CRTL_RX_PASSIVE}, {6, 200}});
  f.len = 2;  // data[6] lies beyond len
  const auto info = decode_error_frame(f);
  REQUIRE(info);
  CHECK(info->error_passive);
  CHECK(info->tx_error_counter == 0);
}

TEST_CASE("received frames: DLC above 8 and 29-bit ids are rejected, data and RTR frames converted") {
  CanFrame out;
  can_frame f{};
  f.can_id = 0x181;
  f.len = 3;
  f.data[0] = 1;
  f.data[1] = 2;
  f.data[2] = 3;
  f.data[3] = 99;  // beyond the DLC: must not be copied
  REQUIRE(from_kernel_frame(f, out) == RxFrameKind::kData);
  CHECK(out.id == 0x181);
  CHECK(out.dlc == 3);
  CHECK_FALSE(out.rtr);
  CHECK(out.data[2] == 3);
  CHECK(out.data[3] == 0);

  f.len = 8;
  f.len8_dlc = 12;  // raw DLC 12 on the wire with an 8-byte payload
  CHECK(wire_dlc(f) == 12);
  CHECK(from_kernel_frame(f, out) == RxFrameKind::kInvalidDlc);
  f.len8_dlc = 0;
  f.len = 9;
  CHECK(from_kernel_frame(f, out) == RxFrameKind::kInvalidDlc);

  f.len = 8;
  f.can_id = 0x181 | CAN_EFF_FLAG;
  CHECK(from_kernel_frame(f, out) == RxFrameKind::kExtendedId);
  f.can_id = 0x181 | CAN_ERR_FLAG;
  CHECK(from_kernel_frame(f, out) == RxFrameKind::kError);

  f.can_id = 0x701 | CAN_RTR_FLAG;
  f.len = 1;
  REQUIRE(from_kernel_frame(f, out) == RxFrameKind::kData);
  CHECK(out.rtr);
  CHECK(out.id == 0x701);
}

TEST_CASE("frames to send: ids above 0x7FF and DLC above 8 are refused") {
  can_frame raw{};
  CanFrame f;
  f.id = 0x7FF;
  f.dlc = 8;
  f.data = {1, 2, 3, 4, 5, 6, 7, 8};
  REQUIRE(to_kernel_frame(f, raw));
  CHECK(raw.can_id == 0x7FF);
  CHECK(raw.len == 8);
  CHECK(raw.data[7] == 8);
  f.id = 0x800;
  CHECK_FALSE(to_kernel_frame(f, raw));
  f.id = 0x100;
  f.dlc = 9;
  CHECK_FALSE(to_kernel_frame(f, raw));
  f.dlc = 0;
  f.rtr = true;
  REQUIRE(to_kernel_frame(f, raw));
  CHECK((raw.can_id & CAN_RTR_FLAG) != 0);
}

TEST_CASE("open names the interface and the cause when it fails") {
  SocketCanBus bus;
  const auto missing = setup_error_of([&] { bus.open("bikesimnone0"); });
  REQUIRE(missing);
  CHECK_FALSE(bus.is_open());
  CHECK(says(missing, "'bikesimnone0'"));
  const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (probe < 0) {
    // The build machines' kernel: no CAN at all.
    CHECK(missing->error().kind == SocketCanErrorKind::kNoSocketCan);
    CHECK(says(missing, "this kernel has no SocketCAN (PF_CAN) support; run the test in the VM harness"));
  } else {
    ::close(probe);
    CHECK(missing->error().kind == SocketCanErrorKind::kNoSuchInterface);
    CHECK(says(missing, "does not exist"));
  }
  const auto empty = setup_error_of([&] { bus.open(""); });
  CHECK(says(empty, "1 to 15 characters"));
  const auto too_long = setup_error_of([&] { bus.open("a-name-longer-than-ifnamsiz"); });
  REQUIRE(too_long);
  CHECK(too_long->error().kind == SocketCanErrorKind::kBadInterfaceName);
  CHECK(too_long->error().value == 27);  // the name's length
  SocketCanOptions bad_mask;
  bad_mask.error_mask = CAN_ERR_FLAG;
  const auto mask = setup_error_of([&] { bus.open("vcan0", bad_mask); });
  INFO("error: ", mask ? mask->what() : "none");
  CHECK(says(mask, "CAN_ERR_MASK"));
  CHECK_FALSE(bus.is_open());
}

TEST_CASE("calls on a closed bus fail without touching the kernel") {
  SocketCanBus bus;
  CanFrame f;
  CHECK(bus.send(f) == SendResult::kError);
  CHECK(bus.stats().send_errors == 1);
  CHECK(bus.last_io_error().kind == SocketCanErrorKind::kNotOpen);
  CHECK(bus.last_io_error().call == SocketCanCall::kSend);
  CHECK_FALSE(bus.receive(f));
  const std::uint32_t ids[] = {0x181};
  const auto filters = setup_error_of([&] { bus.set_filters(ids); });
  CHECK(says(filters, "set_filters before a successful open"));
  const auto mask = setup_error_of([&] { bus.set_error_mask(CAN_ERR_MASK); });
  CHECK(says(mask, "set_error_mask before a successful open"));
  const auto all = setup_error_of([&] { bus.accept_all_ids(); });
  CHECK(says(all, "accept_all_ids before a successful open"));
}

TEST_CASE("SocketCanRig: a bus that cannot open throws SocketCanRigError naming the step and the interface") {
  CanRigConfig cfg;
  cfg.interface = "bikesimnone0";
  bool thrown = false;
  try {
    SocketCanRig rig(cfg);
  } catch (const SocketCanRigError& e) {
    thrown = true;
    CHECK(e.step() == SocketCanRigError::Step::kOpen);
    CHECK(std::string(e.what()).find("CAN interface 'bikesimnone0'") != std::string::npos);
    // The bus's own error comes with it: the same kind that SocketCanBus::open throws on this kernel.
    SocketCanBus bus;
    const auto direct = setup_error_of([&] { bus.open("bikesimnone0"); });
    REQUIRE(direct);
    CHECK(e.error() == direct->error());
  }
  CHECK(thrown);
}
