// candump -L lines to frames and back, and the CANopen decoder over a log of an in-process run.
#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "bikesim/can/can_rig.hpp"
#include "bikesim/rig/candump_log.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "test_canopen_support.hpp"

using namespace bikesim;

TEST_CASE("candump -L lines parse, including RTR and empty data") {
  const rig::CandumpParse a = rig::parse_candump_line("(1702345.123456) vcan0 181#3702000000FF");
  REQUIRE(a.ok());
  const can::CanFrame& f = a.value().frame;
  CHECK(a.value().interface == "vcan0");
  CHECK(f.id == 0x181);
  CHECK(f.dlc == 6);
  CHECK(f.data[0] == 0x37);
  CHECK(f.data[5] == 0xFF);
  CHECK(f.timestamp_ns == 1702345123456000ull);
  const rig::CandumpParse empty = rig::parse_candump_line("(0.000001) can0 080#");
  REQUIRE(empty.ok());
  CHECK(empty.value().frame.id == 0x80);
  CHECK(empty.value().frame.dlc == 0);
  CHECK(empty.value().interface == "can0");
  const rig::CandumpParse rtr = rig::parse_candump_line("(1.5) can0 701#R");
  REQUIRE(rtr.ok());
  CHECK(rtr.value().frame.rtr);
  for (const char* bad :
       {"", "181#00", "(x) vcan0 181#00", "(1.0) vcan0 1811#00", "(1.0) vcan0 181#0", "(1.0) vcan0 181#0G",
        "(1.0) vcan0 181#001122334455667788", "(1.0) vcan0 G81#00", "(1.0) vcan0"}) {
    CAPTURE(std::string(bad));
    const rig::CandumpParse refused = rig::parse_candump_line(bad);
    CHECK_FALSE(refused.ok());
    CHECK(refused.error().find("allowed") != std::string::npos);
    CHECK(refused.error().find(std::string("\"") + bad + "\"") != std::string::npos);  // names the line
  }
}

TEST_CASE("a recorded in-process run replays through the parser and the decoder") {
  can::LoopbackMedium medium(2);
  test::FrameTap tap;
  tap.attach(medium);
  test::SimClock clock(&medium);
  rig::RigEmulatorConfig cfg;
  rig::RigEmulator emu(medium.endpoint(1), cfg, nullptr, {});
  clock.pump = [&](std::uint64_t t) { emu.poll(t); };
  emu.power_on(clock.now_ns());
  can::CanRig rig(medium.endpoint(0), clock, cfg.can);
  REQUIRE(rig.start());
  REQUIRE(rig.enable_blocking());
  for (int k = 0; k < 100; ++k) {
    rig.read();
    rig.command(0.5);
    rig.end_cycle(1'000'000);
    clock.sleep_for_ns(1'000'000);
  }
  // The tap sees frames at send time (stamp 0 in the tap): stamp them with their index for the log.
  std::ostringstream log;
  for (std::size_t i = 0; i < tap.frames.size(); ++i) {
    can::CanFrame f = tap.frames[i];
    f.timestamp_ns = 1'000'000'000ull + i * 1000;
    log << rig::format_candump_line(f, "vcan0") << "\n";
  }
  std::istringstream in(log.str());
  std::string line;
  std::size_t n = 0;
  int syncs = 0, rpdo = 0, tpdo_enabled = 0, sdo = 0, nmt = 0, unknown = 0;
  while (std::getline(in, line)) {
    const rig::CandumpParse parsed = rig::parse_candump_line(line);
    REQUIRE_MESSAGE(parsed.ok(), parsed.error());
    const can::CanFrame& f = parsed.value().frame;
    const can::CanFrame& orig = tap.frames[n++];
    CHECK(f.id == orig.id);
    CHECK(f.dlc == orig.dlc);
    CHECK(f.data == orig.data);
    const std::string d = rig::describe_canopen_frame(f, cfg.can);
    syncs += d == "SYNC";
    rpdo += d.rfind("RPDO1 drive controlword=", 0) == 0;
    tpdo_enabled += d.find("(Operation enabled)") != std::string::npos;
    sdo += d.rfind("SDO ", 0) == 0;
    nmt += d.rfind("NMT ", 0) == 0;
    unknown += d.rfind("unknown", 0) == 0;
  }
  CHECK(n == tap.frames.size());
  CHECK(syncs >= 100);
  CHECK(rpdo == syncs);  // RPDO1 then SYNC, every cycle
  CHECK(tpdo_enabled >= 100);
  // Boot configuration, all expedited, request + answer each: drive 0x6502, 0x6060, 0x6061, 0x1017, 0x1016:01
  // and 7 writes per PDO (3 PDOs); sensor 0x1017 and 7 writes for its TPDO1: 34 transfers.
  CHECK(sdo == 2 * 34);
  CHECK(nmt == 4);  // reset communication + start, for both nodes
  CHECK(unknown == 0);
  can::CanFrame abort_frame;
  abort_frame.id = 0x581;
  abort_frame.dlc = 8;
  abort_frame.data = {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06};
  CHECK(rig::describe_canopen_frame(abort_frame, cfg.can) ==
        "SDO drive -> master abort 0x6060:00 0x06090030 Invalid value for parameter (download only)");
}
