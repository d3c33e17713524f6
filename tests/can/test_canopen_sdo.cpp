// SDO client against the SDO server over an in-process bus: expedited and segmented transfers both ways,
// aborts by name, toggle errors on both sides, timeouts, and the blocking helper.
#include <doctest/doctest.h>

#include <cstring>
#include <string>

#include "bikesim/can/canopen_ids.hpp"
#include "bikesim/can/drive/sdo_server.hpp"
#include "bikesim/can/sdo_abort.hpp"
#include "bikesim/can/sdo_blocking.hpp"
#include "bikesim/can/sdo_client.hpp"
#include "test_canopen_support.hpp"

using namespace bikesim::can;
using bikesim::test::FrameTap;
using bikesim::test::SimClock;

namespace {
constexpr std::uint64_t kTimeout = 50'000'000;

struct Fixture {
  LoopbackMedium medium{2};
  ObjectDictionary od;
  SdoServer server{medium.endpoint(1), 5, od};
  SdoClient client{medium.endpoint(0), 5};
  std::uint64_t now = 0;
  FrameTap tap;
  Fixture() {
    od.add_u32(0x1000, 0, OdAccess::kRo, 0x00020192);
    od.add_u8(0x6060, 0, OdAccess::kRw, 0);
    od.add_u16(0x1017, 0, OdAccess::kRw, 0);
    od.add_u32(0x1016, 1, OdAccess::kRw, 0);
    od.add_string(0x1008, 0, OdAccess::kConst, "bikesim emulated drive, 31 chars");
    od.add(0x2100, 0, OdAccess::kRw, {}, true);  // domain
    od.add_u32(0x2200, 0, OdAccess::kWo, 0);
    tap.attach(medium);
  }
  // Runs both sides until the client finishes (or 1 s).
  SdoStatus run() {
    CanFrame f;
    for (int i = 0; i < 10000 && client.busy(); ++i) {
      while (medium.endpoint(1).receive(f)) server.on_frame(f, now);
      while (medium.endpoint(0).receive(f)) client.on_frame(f, now);
      now += 100'000;
      client.poll(now);
      server.poll(now);
    }
    return client.status();
  }
};
}  // namespace

TEST_CASE("expedited download and upload of 1, 2 and 4 bytes") {
  Fixture fx;
  const std::uint8_t mode = 9;
  REQUIRE(fx.client.start_download(0x6060, 0, &mode, 1, fx.now, kTimeout));
  CHECK(fx.run() == SdoStatus::kDone);
  CHECK(fx.od.get_u32(0x6060, 0) == 9);
  // The request is expedited with size indicated: 0x2F = ccs 1, n = 3, e = 1, s = 1.
  CHECK(fx.tap.frames.front().id == 0x605);
  CHECK(fx.tap.frames.front().data[0] == 0x2F);
  CHECK(fx.tap.frames.back().id == 0x585);
  CHECK(fx.tap.frames.back().data[0] == 0x60);

  const std::uint8_t hb[2] = {0x32, 0x00};
  REQUIRE(fx.client.start_download(0x1017, 0, hb, 2, fx.now, kTimeout));
  CHECK(fx.run() == SdoStatus::kDone);
  CHECK(fx.od.get_u32(0x1017, 0) == 50);

  REQUIRE(fx.client.start_upload(0x1000, 0, fx.now, kTimeout));
  CHECK(fx.run() == SdoStatus::kDone);
  CHECK(fx.client.size() == 4);
  CHECK(fx.client.value_u32() == 0x00020192);
  CHECK(fx.client.segments() == 0);
}

TEST_CASE("segmented upload of a string and segmented download with alternating toggle") {
  Fixture fx;
  REQUIRE(fx.client.start_upload(0x1008, 0, fx.now, kTimeout));
  CHECK(fx.run() == SdoStatus::kDone);
  const std::string name(reinterpret_cast<const char*>(fx.client.data()), fx.client.size());
  CHECK(name == "bikesim emulated drive, 31 chars");
  CHECK(fx.client.segments() == 5);  // 32 bytes in 7-byte segments
  // Upload segment requests alternate the toggle bit: 0x60, 0x70, 0x60, ...
  int seen = 0;
  for (const CanFrame& f : fx.tap.frames) {
    if (f.id == 0x605 && (f.data[0] & 0xE0) == 0x60) {
      CHECK(((f.data[0] >> 4) & 1) == (seen % 2));
      ++seen;
    }
  }
  CHECK(seen == 5);

  std::uint8_t blob[20];
  for (int i = 0; i < 20; ++i) blob[i] = static_cast<std::uint8_t>(100 + i);
  REQUIRE(fx.client.start_download(0x2100, 0, blob, sizeof blob, fx.now, kTimeout));
  CHECK(fx.run() == SdoStatus::kDone);
  CHECK(fx.client.segments() == 3);
  const OdEntry* e = fx.od.find(0x2100, 0);
  REQUIRE(e);
  REQUIRE(e->value.size() == 20);
  CHECK(std::memcmp(e->value.data(), blob, 20) == 0);

  // A 4-byte value can be forced through the segmented protocol too.
  const std::uint8_t v[4] = {1, 2, 3, 4};
  REQUIRE(fx.client.start_download(0x1016, 1, v, 4, fx.now, kTimeout, true));
  CHECK(fx.run() == SdoStatus::kDone);
  CHECK(fx.client.segments() == 1);
  CHECK(fx.od.get_u32(0x1016, 1) == 0x04030201);
}

TEST_CASE("server aborts carry the CiA 301 codes") {
  Fixture fx;
  std::uint8_t b[4] = {1, 0, 0, 0};
  // The request just started ends in an abort with `code`.
  auto aborted_with = [&](std::uint32_t code) {
    CHECK(fx.run() == SdoStatus::kAborted);
    CHECK(fx.client.abort_code() == code);
  };
  SUBCASE("requests the object dictionary refuses, each with its CiA 301 abort code") {
    // An upload when `bytes` is 0, else a download of that many bytes.
    struct Refused {
      const char* what;
      std::uint16_t index;
      std::uint8_t sub;
      std::size_t bytes;
      std::uint32_t code;
    };
    const Refused refused[] = {
        {"object does not exist", 0x5555, 0, 0, kSdoAbortNoObject},
        {"sub-index does not exist", 0x1016, 7, 0, kSdoAbortNoSubIndex},
        {"write to a read-only object", 0x1000, 0, 4, kSdoAbortReadOnly},
        {"read of a write-only object", 0x2200, 0, 0, kSdoAbortWriteOnly},
        {"length too high (4 bytes to a u8)", 0x6060, 0, 4, kSdoAbortLengthTooHigh},
        {"length too low (2 bytes to a u32)", 0x1016, 1, 2, kSdoAbortLengthTooLow},
    };
    for (const Refused& r : refused) {
      CAPTURE(r.what);
      REQUIRE((r.bytes == 0 ? fx.client.start_upload(r.index, r.sub, fx.now, kTimeout)
                            : fx.client.start_download(r.index, r.sub, b, r.bytes, fx.now, kTimeout)));
      aborted_with(r.code);
    }
  }
  SUBCASE("an injected abort answers the next request on that index only") {
    fx.server.inject_abort(0x6060, kSdoAbortDeviceState);
    REQUIRE(fx.client.start_download(0x6060, 0, b, 1, fx.now, kTimeout));
    aborted_with(0x08000022u);
    CHECK(std::string(sdo_abort_name(fx.client.abort_code())).find("device state") != std::string::npos);
    REQUIRE(fx.client.start_download(0x6060, 0, b, 1, fx.now, kTimeout));
    CHECK(fx.run() == SdoStatus::kDone);
  }
  SUBCASE("the validation callback of an object refuses a value") {
    fx.od.find(0x6060, 0)->on_write = [](const std::vector<std::uint8_t>& v) -> std::uint32_t {
      return v[0] == 9 || v[0] == 3 ? 0u : std::uint32_t{kSdoAbortInvalidValue};
    };
    b[0] = 7;
    REQUIRE(fx.client.start_download(0x6060, 0, b, 1, fx.now, kTimeout));
    aborted_with(kSdoAbortInvalidValue);
    CHECK(fx.od.get_u32(0x6060, 0) == 0);
  }
}

TEST_CASE("a silent server makes the client time out and send abort 0x05040000") {
  Fixture fx;
  fx.server.set_silent(true);
  REQUIRE(fx.client.start_upload(0x1000, 0, fx.now, kTimeout));
  CHECK(fx.run() == SdoStatus::kTimedOut);
  CHECK(fx.client.abort_code() == kSdoAbortTimeout);
  CHECK(fx.now >= kTimeout);
  const CanFrame& last = fx.tap.frames.back();
  CHECK(last.id == 0x605);
  CHECK(last.data[0] == 0x80);
  CHECK(sdo::frame_u32(last) == kSdoAbortTimeout);
  CHECK(sdo::frame_index(last) == 0x1000);
}

TEST_CASE("toggle errors are aborted with 0x05030000 on either side") {
  LoopbackMedium medium(2);
  SdoClient client(medium.endpoint(0), 5);
  CanFrame f;
  SUBCASE("client sees a server segment with the wrong toggle") {
    REQUIRE(client.start_upload(0x1008, 0, 0, kTimeout));
    CanFrame r;
    r.id = 0x585;
    r.dlc = 8;
    r.data = {0x41, 0x08, 0x10, 0x00, 20, 0, 0, 0};  // segmented, 20 bytes
    CHECK(client.on_frame(r, 1));
    r.data = {0x10, 'a', 'b', 'c', 'd', 'e', 'f', 'g'};  // toggle 1 but 0 expected
    CHECK(client.on_frame(r, 2));
    CHECK(client.status() == SdoStatus::kLocalError);
    CHECK(client.abort_code() == kSdoAbortToggleBit);
    CanFrame last;
    while (medium.endpoint(1).receive(f)) last = f;
    CHECK(last.data[0] == 0x80);
    CHECK(sdo::frame_u32(last) == kSdoAbortToggleBit);
  }
  SUBCASE("server sees a client segment with the wrong toggle") {
    ObjectDictionary od;
    od.add(0x2100, 0, OdAccess::kRw, {}, true);
    SdoServer server(medium.endpoint(1), 5, od);
    CanFrame q;
    q.id = 0x605;
    q.dlc = 8;
    q.data = {0x21, 0x00, 0x21, 0x00, 14, 0, 0, 0};
    CHECK(server.on_frame(q, 0));
    q.data = {0x10, 1, 2, 3, 4, 5, 6, 7};  // toggle 1 first: wrong
    CHECK(server.on_frame(q, 1));
    CHECK(server.last_abort_code() == kSdoAbortToggleBit);
  }
  SUBCASE("an answer to another object is a protocol error") {
    REQUIRE(client.start_upload(0x1000, 0, 0, kTimeout));
    CanFrame r;
    r.id = 0x585;
    r.dlc = 8;
    r.data = {0x43, 0x01, 0x10, 0x00, 1, 2, 3, 4};  // 0x1001
    client.on_frame(r, 1);
    CHECK(client.status() == SdoStatus::kLocalError);
  }
}

TEST_CASE("the client refuses a second transfer while busy and sizes beyond its buffer") {
  LoopbackMedium medium(2);
  SdoClient client(medium.endpoint(0), 5);
  REQUIRE(client.start_upload(0x1000, 0, 0, kTimeout));
  CHECK_FALSE(client.start_upload(0x1001, 0, 0, kTimeout));
  CHECK(client.busy());
  client.abort(kSdoAbortGeneral);
  CHECK_FALSE(client.busy());
  std::uint8_t big[kSdoMaxBytes + 1] = {};
  CHECK_FALSE(client.start_download(0x2100, 0, big, sizeof big, 0, kTimeout));
  CHECK(client.status() == SdoStatus::kLocalError);
  CHECK_FALSE(client.start_download(0x2100, 0, big, 0, 0, kTimeout));
  // Frames of other nodes are not consumed.
  CanFrame other;
  other.id = 0x586;
  other.dlc = 8;
  CHECK_FALSE(client.on_frame(other, 0));
}

TEST_CASE("blocking helpers run the transfer to its end and hand other frames on") {
  LoopbackMedium medium(2);
  SimClock clock(&medium);
  ObjectDictionary od;
  od.add_u16(0x1017, 0, OdAccess::kRw, 0);
  SdoServer server(medium.endpoint(1), 9, od);
  clock.pump = [&](std::uint64_t t) {
    CanFrame f;
    while (medium.endpoint(1).receive(f)) {
      server.on_frame(f, t);
      // Something else on the bus meanwhile: a heartbeat of node 3.
      CanFrame hb;
      hb.id = 0x703;
      hb.dlc = 1;
      hb.data[0] = 0x05;
      medium.endpoint(1).send(hb);
    }
  };
  struct Counter : FrameListener {
    int n = 0;
    void on_frame(const CanFrame& f, std::uint64_t) override { n += f.id == 0x703; }
  } other;
  SdoClient client(medium.endpoint(0), 9);
  SdoBlockingOptions opt;
  opt.other = &other;
  CHECK(sdo_write_blocking(client, medium.endpoint(0), clock, 0x1017, 0, 100, 2, opt) == SdoStatus::kDone);
  CHECK(od.get_u32(0x1017, 0) == 100);
  CHECK(sdo_upload_blocking(client, medium.endpoint(0), clock, 0x1017, 0, opt) == SdoStatus::kDone);
  CHECK(client.value_u32() == 100);
  CHECK(other.n >= 1);
  const std::uint64_t t0 = clock.now_ns();
  server.set_silent(true);
  opt.timeout_ns = 20'000'000;
  CHECK(sdo_upload_blocking(client, medium.endpoint(0), clock, 0x1017, 0, opt) == SdoStatus::kTimedOut);
  CHECK(clock.now_ns() - t0 >= 20'000'000);
}
