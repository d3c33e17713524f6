// SDO client over SocketCAN on vcan0 against the bikesim-rig process (run in the QEMU guest: ctest
// vcan.test_canopen_sdo_vcan): expedited and segmented transfers both ways, aborts by name, a timeout.
#include <doctest/doctest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "bikesim/can/clock.hpp"
#include "bikesim/can/nmt.hpp"
#include "bikesim/can/sdo_abort.hpp"
#include "bikesim/can/sdo_blocking.hpp"
#include "bikesim/can/socketcan_bus.hpp"
#include "child_process.hpp"

using namespace bikesim::can;

namespace {
struct Emulator {
  std::string log = "/tmp/" + bikesim::test::unique_name("sdo-vcan-rig") + ".log";
  bikesim::test::ChildProcess rig{{BIKESIM_RIG_EXE, "--can", "vcan0"}, {}, log};
  // It answers once it says that it emulates the nodes. A fixed 0.5 s was too short for the software-emulated
  // guest on a loaded host (the first upload timed out); the wait is bounded at 30 s.
  bool ready = bikesim::test::wait_for_text(log, "emulating drive node", std::chrono::seconds(30));
  ~Emulator() {
    rig.signal(SIGTERM);
    rig.wait(std::chrono::seconds(10));
    std::cerr << bikesim::test::read_file(log);  // its log, as it used to write it to ours
    std::remove(log.c_str());
  }
};
Emulator& emulator() {
  static Emulator e;
  return e;
}
struct Link {
  SocketCanBus bus;
  MonotonicClock clock;
  SdoClient sdo{bus, 1};
  SdoBlockingOptions opt;
  Link() {
    REQUIRE(emulator().ready);
    REQUIRE_NOTHROW(bus.open("vcan0"));
    opt.timeout_ns = 2'000'000'000;  // generous: software-emulated guest
  }
};
}  // namespace

TEST_CASE("expedited and segmented uploads from the emulated drive") {
  Link l;
  REQUIRE(sdo_upload_blocking(l.sdo, l.bus, l.clock, 0x1000, 0, l.opt) == SdoStatus::kDone);
  CHECK(l.sdo.size() == 4);
  REQUIRE(sdo_upload_blocking(l.sdo, l.bus, l.clock, 0x1008, 0, l.opt) == SdoStatus::kDone);
  CHECK(std::string(reinterpret_cast<const char*>(l.sdo.data()), l.sdo.size()) == "bikesim-rig drive node 1");
  CHECK(l.sdo.segments() == 4);  // 24 bytes in 7-byte segments
  REQUIRE(sdo_upload_blocking(l.sdo, l.bus, l.clock, 0x6502, 0, l.opt) == SdoStatus::kDone);
  CHECK((l.sdo.value_u32() & 0x104u) == 0x104u);  // CSV and PV
}

TEST_CASE("expedited and segmented downloads read back") {
  Link l;
  CHECK(sdo_write_blocking(l.sdo, l.bus, l.clock, 0x1017, 0, 250, 2, l.opt) == SdoStatus::kDone);
  REQUIRE(sdo_upload_blocking(l.sdo, l.bus, l.clock, 0x1017, 0, l.opt) == SdoStatus::kDone);
  CHECK(l.sdo.value_u32() == 250);
  CHECK(sdo_write_blocking(l.sdo, l.bus, l.clock, 0x1017, 0, 0, 2, l.opt) == SdoStatus::kDone);
  std::uint8_t blob[40];
  for (int i = 0; i < 40; ++i) blob[i] = static_cast<std::uint8_t>(3 * i + 1);
  REQUIRE(sdo_download_blocking(l.sdo, l.bus, l.clock, 0x2100, 0, blob, sizeof blob, l.opt) ==
          SdoStatus::kDone);
  CHECK(l.sdo.segments() == 6);
  REQUIRE(sdo_upload_blocking(l.sdo, l.bus, l.clock, 0x2100, 0, l.opt) == SdoStatus::kDone);
  REQUIRE(l.sdo.size() == sizeof blob);
  CHECK(std::memcmp(l.sdo.data(), blob, sizeof blob) == 0);
}

TEST_CASE("aborts from the emulated drive carry their CiA 301 codes") {
  Link l;
  CHECK(sdo_upload_blocking(l.sdo, l.bus, l.clock, 0x5555, 0, l.opt) == SdoStatus::kAborted);
  CHECK(l.sdo.abort_code() == kSdoAbortNoObject);
  CHECK(sdo_upload_blocking(l.sdo, l.bus, l.clock, 0x1016, 9, l.opt) == SdoStatus::kAborted);
  CHECK(l.sdo.abort_code() == kSdoAbortNoSubIndex);
  CHECK(sdo_write_blocking(l.sdo, l.bus, l.clock, 0x6041, 0, 0, 2, l.opt) == SdoStatus::kAborted);
  CHECK(l.sdo.abort_code() == kSdoAbortReadOnly);
  CHECK(sdo_write_blocking(l.sdo, l.bus, l.clock, 0x6060, 0, 7, 1, l.opt) == SdoStatus::kAborted);
  CHECK(l.sdo.abort_code() == kSdoAbortInvalidValue);
  CHECK(std::string(sdo_abort_name(l.sdo.abort_code())) == "Invalid value for parameter (download only)");
  CHECK(sdo_write_blocking(l.sdo, l.bus, l.clock, 0x1017, 0, 1, 4, l.opt) == SdoStatus::kAborted);
  CHECK(l.sdo.abort_code() == kSdoAbortLengthTooHigh);
}

TEST_CASE("a node that does not exist times out with abort 0x05040000") {
  Link l;
  SdoClient nobody(l.bus, 42);
  SdoBlockingOptions opt;
  opt.timeout_ns = 100'000'000;
  CHECK(sdo_upload_blocking(nobody, l.bus, l.clock, 0x1000, 0, opt) == SdoStatus::kTimedOut);
  CHECK(nobody.abort_code() == kSdoAbortTimeout);
}
