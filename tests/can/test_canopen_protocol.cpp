// Pure protocol tests: bus load formula, SDO abort names, EMCY decoding, NMT/heartbeat frames, PDO packing.
#include <doctest/doctest.h>

#include <cstring>
#include <string>

#include "bikesim/can/bus_load.hpp"
#include "bikesim/can/emcy.hpp"
#include "bikesim/can/nmt.hpp"
#include "bikesim/can/pdo.hpp"
#include "bikesim/can/sdo_abort.hpp"
#include "bikesim/can/testing/loopback_bus.hpp"

using namespace bikesim::can;

TEST_CASE("worst-case frame bits follow 47 + 8n + floor((34 + 8n - 1) / 4)") {
  // Davis, Burns, Bril, Lukkien (Real-Time Systems 35, 2007), eq. (1): an 8-byte frame takes 135 bits.
  CHECK(can_frame_bits_worst_case(8) == 135);
  CHECK(can_frame_bits_worst_case(0) == 55);
  CHECK(can_frame_bits_worst_case(1) == 65);
  CHECK(can_frame_bits_worst_case(6) == 115);
  for (unsigned n = 0; n <= 8; ++n) {
    CHECK(can_frame_bits_worst_case(n) == 47 + 8 * n + (34 + 8 * n - 1) / 4);
    if (n > 0) CHECK(can_frame_bits_worst_case(n) > can_frame_bits_worst_case(n - 1));
  }
  BusLoadCalculator c;
  c.add_frame(6);
  c.add_frame(0);
  c.add_frame(1, 0.5);
  const BusLoad l = c.result(1e6, 1e-3);
  CHECK(l.frames_per_cycle == doctest::Approx(2.5));
  CHECK(l.bits_per_cycle == doctest::Approx(115 + 55 + 32.5));
  CHECK(l.load_fraction == doctest::Approx((115 + 55 + 32.5) / 1000.0));
  CHECK(BusLoadCalculator{}.result(0, 1e-3).load_fraction == 0.0);
}

TEST_CASE("SDO abort codes are named as in CiA 301") {
  CHECK(std::string(sdo_abort_name(0x05040000)) == "SDO protocol timed out");
  CHECK(std::string(sdo_abort_name(0x06020000)) == "Object does not exist in the object dictionary");
  CHECK(std::string(sdo_abort_name(0x06090011)) == "Sub-index does not exist");
  CHECK(std::string(sdo_abort_name(0x06010002)) == "Attempt to write a read only object");
  CHECK(std::string(sdo_abort_name(0x06070010)).find("length of service parameter does not match") !=
        std::string::npos);
  CHECK(std::string(sdo_abort_name(0x08000022)).find("present device state") != std::string::npos);
  CHECK(std::string(sdo_abort_name(0x05030000)) == "Toggle bit not alternated");
  CHECK(std::string(sdo_abort_name(0x12345678)) == "unknown SDO abort code");
  CHECK(sdo_abort_known(kSdoAbortNoData));
  CHECK_FALSE(sdo_abort_known(0));
  // Every enumerator of the table has a name of its own.
  for (std::uint32_t c : {0x05030000u, 0x05040001u, 0x05040005u, 0x06010000u, 0x06010001u, 0x06040041u,
                          0x06040042u, 0x06040043u, 0x06040047u, 0x06060000u, 0x06070012u, 0x06070013u,
                          0x06090030u, 0x06090031u, 0x06090032u, 0x06090036u, 0x060A0023u, 0x08000000u,
                          0x08000020u, 0x08000021u, 0x08000023u, 0x08000024u}) {
    CHECK(sdo_abort_known(c));
  }
}

TEST_CASE("EMCY frames decode and their codes are named, most specific class first") {
  EmcyMessage m;
  m.node_id = 1;
  m.error_code = 0x8130;
  m.error_register = 0x11;
  m.manufacturer = {1, 2, 3, 4, 5};
  const CanFrame f = encode_emcy(m);
  CHECK(f.id == 0x81);
  CHECK(f.dlc == 8);
  EmcyMessage d;
  REQUIRE(decode_emcy(f, d));
  CHECK(d.node_id == 1);
  CHECK(d.error_code == 0x8130);
  CHECK(d.error_register == 0x11);
  CHECK(d.manufacturer[4] == 5);
  CHECK(std::string(emcy_error_code_name(0x8130)) == "Life guard error or heartbeat error");
  CHECK(std::string(emcy_error_code_name(0x2311)) == "Continuous over-current");  // falls back to 0x2310
  CHECK(std::string(emcy_error_code_name(0x4321)) == "Drive temperature");        // 0x4300
  CHECK(std::string(emcy_error_code_name(0x5123)) == "Device hardware");          // 0x5000
  CHECK(std::string(emcy_error_code_name(0x0000)) == "Error reset or no error");
  CHECK(std::string(emcy_error_code_name(0xA000)) == "unknown error code");
  char buf[128];
  CHECK(std::string(emcy_error_register_names(0x11, buf, sizeof buf)) ==
        "generic error, communication error");
  CHECK(std::string(emcy_error_register_names(0, buf, sizeof buf)) == "no error");
  char tiny[8];
  CHECK(std::strlen(emcy_error_register_names(0xFF, tiny, sizeof tiny)) < sizeof tiny);
  CanFrame bad = f;
  bad.dlc = 7;
  CHECK_FALSE(decode_emcy(bad, d));
  bad = f;
  bad.id = 0x80;  // SYNC, not an EMCY
  CHECK_FALSE(decode_emcy(bad, d));
}

TEST_CASE("NMT and heartbeat frames") {
  const CanFrame nmt = make_nmt_frame(NmtCommand::kResetCommunication, 5);
  CHECK(nmt.id == 0);
  CHECK(nmt.dlc == 2);
  CHECK(nmt.data[0] == 0x82);
  CHECK(nmt.data[1] == 5);
  NmtCommand cmd{};
  std::uint8_t node = 0;
  REQUIRE(decode_nmt(nmt, cmd, node));
  CHECK(cmd == NmtCommand::kResetCommunication);
  CHECK(node == 5);
  CanFrame bad = nmt;
  bad.data[0] = 0x03;
  CHECK_FALSE(decode_nmt(bad, cmd, node));
  CHECK(make_sync_frame().id == 0x80);
  CHECK(make_sync_frame().dlc == 0);
  const CanFrame hb = make_heartbeat_frame(2, NmtState::kOperational);
  CHECK(hb.id == 0x702);
  NmtState st{};
  REQUIRE(decode_heartbeat(hb, node, st));
  CHECK(node == 2);
  CHECK(st == NmtState::kOperational);
  bad = hb;
  bad.data[0] = 0x33;  // not a state
  CHECK_FALSE(decode_heartbeat(bad, node, st));
  bad = hb;
  bad.dlc = 2;
  CHECK_FALSE(decode_heartbeat(bad, node, st));
  CHECK(std::string(nmt_state_name(NmtState::kPreOperational)) == "pre-operational");
}

TEST_CASE("heartbeat producer keeps its period and the consumer latches a loss") {
  LoopbackMedium medium(2);
  HeartbeatProducer p(127, 50'000'000);
  CanFrame f;
  int sent = 0;
  for (std::uint64_t t = 0; t <= 1'000'000'000; t += 1'000'000) {
    p.poll(t, medium.endpoint(0));
    while (medium.endpoint(1).receive(f)) {
      CHECK(f.id == 0x77F);
      ++sent;
    }
  }
  CHECK(sent == 21);  // t = 0, 50, ..., 1000 ms
  p.stall(true);
  p.poll(2'000'000'000, medium.endpoint(0));
  CHECK_FALSE(medium.endpoint(1).receive(f));

  HeartbeatConsumer c(3, 100'000'000);
  c.arm(0);
  CHECK_FALSE(c.poll(100'000'000));
  CHECK(c.on_frame(make_heartbeat_frame(3, NmtState::kOperational), 90'000'000));
  CHECK_FALSE(c.on_frame(make_heartbeat_frame(4, NmtState::kOperational), 95'000'000));  // another node
  CHECK_FALSE(c.poll(189'000'000));
  CHECK(c.poll(191'000'000));
  CHECK(c.lost());
  c.on_frame(make_heartbeat_frame(3, NmtState::kBootUp), 200'000'000);
  CHECK(c.lost());  // latched until re-armed
  CHECK(c.boot_ups() == 1);
  c.arm(200'000'000);
  CHECK_FALSE(c.lost());
}

TEST_CASE("PDO mappings pack little-endian bit fields and reject wrong lengths") {
  PdoMapping m;
  REQUIRE(m.add({0x6040, 0, 16, false}));
  REQUIRE(m.add({0x60FF, 0, 32, true}));
  CHECK(m.valid());
  CHECK(m.dlc() == 6);
  CHECK(m.entries[1].mapping_value() == 0x60FF0020u);
  std::int64_t in[2] = {0x000F, -152000};
  CanFrame f;
  REQUIRE(pdo_encode(m, in, f));
  CHECK(f.dlc == 6);
  CHECK(f.data[0] == 0x0F);
  CHECK(f.data[1] == 0x00);
  const auto raw = static_cast<std::uint32_t>(f.data[2] | (f.data[3] << 8) | (f.data[4] << 16) |
                                              (std::uint32_t(f.data[5]) << 24));
  CHECK(static_cast<std::int32_t>(raw) == -152000);
  std::int64_t out[2] = {};
  REQUIRE(pdo_decode(m, f, out));
  CHECK(out[0] == 0x000F);
  CHECK(out[1] == -152000);
  f.dlc = 5;
  CHECK_FALSE(pdo_decode(m, f, out));
  f.dlc = 6;
  f.rtr = true;
  CHECK_FALSE(pdo_decode(m, f, out));

  // Bit-level entries: 3 + 13 + 1 bits = 17 bits -> 3 bytes; signed fields sign-extend.
  PdoMapping b;
  b.add({0x2000, 1, 3, false});
  b.add({0x2000, 2, 13, true});
  b.add({0x2000, 3, 1, false});
  CHECK(b.dlc() == 3);
  std::int64_t bi[3] = {5, -1000, 1};
  REQUIRE(pdo_encode(b, bi, f));
  std::int64_t bo[3] = {};
  REQUIRE(pdo_decode(b, f, bo));
  CHECK(bo[0] == 5);
  CHECK(bo[1] == -1000);
  CHECK(bo[2] == 1);

  PdoMapping too_long;
  for (int i = 0; i < 3; ++i) too_long.add({0x2000, 0, 32, false});
  CHECK_FALSE(too_long.valid());
  CHECK_FALSE(pdo_encode(too_long, bi, f));
  PdoMapping empty;
  CHECK_FALSE(empty.valid());
  const PdoEntry e = pdo_entry_from_mapping_value(0x60410010u);
  CHECK(e.index == 0x6041);
  CHECK(e.sub == 0);
  CHECK(e.bits == 16);
}

TEST_CASE("loopback medium delivers to the other endpoints only and counts overflow") {
  LoopbackMedium medium(3);
  CanFrame f;
  f.id = 0x123;
  f.dlc = 1;
  REQUIRE(medium.endpoint(0).send(f) == SendResult::kSent);
  CanFrame r;
  CHECK_FALSE(medium.endpoint(0).receive(r));
  CHECK(medium.endpoint(1).receive(r));
  CHECK(r.id == 0x123);
  CHECK(medium.endpoint(2).receive(r));
  medium.endpoint(0).set_tx_blocked(true);
  CHECK(medium.endpoint(0).send(f) == SendResult::kQueueFull);
  CHECK(medium.endpoint(0).errors().tx_queue_full == 1);
  medium.endpoint(0).set_tx_blocked(false);
  for (std::size_t i = 0; i < LoopbackEndpoint::kCapacity + 3; ++i) medium.endpoint(0).send(f);
  CHECK(medium.endpoint(1).errors().rx_overflow == 3);
}
