// The rig emulator's fault-script parser and its emulated nodes' CiA 301 behaviour seen from the bus.
#include <doctest/doctest.h>

#include <string>

#include "bikesim/can/canopen_ids.hpp"
#include "bikesim/can/nmt.hpp"
#include "bikesim/can/sdo_abort.hpp"
#include "bikesim/can/sdo_blocking.hpp"
#include "bikesim/can/testing/loopback_bus.hpp"
#include "bikesim/rig/fault_script.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "test_canopen_support.hpp"

using namespace bikesim;
using namespace bikesim::rig;

TEST_CASE("fault lines parse into events") {
  std::string err;
  auto e = parse_fault_line("250 drop-tpdo 40", err);
  REQUIRE(e);
  CHECK(e->at_ms == 250.0);
  CHECK(e->action == FaultAction::kDropTpdo);
  CHECK(e->duration_ms == 40.0);
  e = parse_fault_line("0 sdo-abort 0x6060 0x06090030", err);
  REQUIRE(e);
  CHECK(e->action == FaultAction::kSdoAbort);
  CHECK(e->arg == 0x6060);
  CHECK(e->code == 0x06090030u);
  e = parse_fault_line("10 emcy 0x2310 0x03", err);
  REQUIRE(e);
  CHECK(e->code == 0x2310);
  CHECK(e->arg == 0x03);
  e = parse_fault_line("10 emcy 0x8130", err);
  REQUIRE(e);
  CHECK(e->arg == 0x01);
  CHECK(parse_fault_line("1 reboot", err));
  CHECK(parse_fault_line("1 stop-sensor", err));
  CHECK(parse_fault_line("1 stall-heartbeat 300", err));
  CHECK(parse_fault_line("1 wrong-dlc 5", err));
}

TEST_CASE("bad fault lines are refused with what is allowed") {
  std::string err;
  for (const char* line :
       {"", "100", "x reboot", "-5 reboot", "10 explode", "10 drop-tpdo", "10 drop-tpdo -3", "10 reboot now",
        "10 emcy 0x10000", "10 emcy 0", "10 sdo-abort 0x6060", "10 emcy 0x1000 0x100"}) {
    CAPTURE(std::string(line));
    CHECK_FALSE(parse_fault_line(line, err));
    CHECK(err.find("allowed") != std::string::npos);
  }
  CHECK_FALSE(parse_fault_line("10 explode", err));
  CHECK(err.find("unknown action 'explode'") != std::string::npos);
}

TEST_CASE("fault scripts skip comments and name the line of an error") {
  std::string err;
  auto s = parse_fault_script("# test\n\n100 reboot\n  200 drop-tpdo 10\r\n", "f.txt", err);
  REQUIRE(s);
  REQUIRE(s->size() == 2);
  CHECK((*s)[1].action == FaultAction::kDropTpdo);
  CHECK_FALSE(parse_fault_script("100 reboot\n200 fly\n", "f.txt", err));
  CHECK(err.rfind("f.txt:2: ", 0) == 0);
}

TEST_CASE("emulated nodes boot, answer SDO and refuse invalid PDO mappings") {
  can::LoopbackMedium medium(2);
  test::SimClock clock(&medium);
  RigEmulatorConfig cfg;
  RigEmulator emu(medium.endpoint(1), cfg, nullptr, {});
  clock.pump = [&](std::uint64_t t) { emu.poll(t); };
  emu.power_on(clock.now_ns());
  can::CanFrame f;
  int boot_ups = 0;
  while (medium.endpoint(0).receive(f)) {
    std::uint8_t node = 0;
    can::NmtState st{};
    if (can::decode_heartbeat(f, node, st) && st == can::NmtState::kBootUp) ++boot_ups;
  }
  CHECK(boot_ups == 2);
  CHECK(emu.drive().nmt_state() == can::NmtState::kPreOperational);
  auto& bus = medium.endpoint(0);
  can::SdoClient sdo(bus, 1);
  // Device name: a segmented upload.
  REQUIRE(can::sdo_upload_blocking(sdo, bus, clock, 0x1008, 0) == can::SdoStatus::kDone);
  CHECK(std::string(reinterpret_cast<const char*>(sdo.data()), sdo.size()) == "bikesim-rig drive node 1");
  // 0x6502: CSV and PV (velocity), CST and PT (torque, for haptic_law = kinematic-torque).
  REQUIRE(can::sdo_upload_blocking(sdo, bus, clock, 0x6502, 0) == can::SdoStatus::kDone);
  CHECK(sdo.value_u32() == ((1u << 9) | (1u << 8) | (1u << 3) | (1u << 2)));
  // Mode 7 (interpolated position) is not supported.
  CHECK(can::sdo_write_blocking(sdo, bus, clock, 0x6060, 0, 7, 1) == can::SdoStatus::kAborted);
  CHECK(sdo.abort_code() == can::kSdoAbortInvalidValue);
  // Mapping entries may only change while sub 0 is 0 (CiA 301 7.4.8).
  CHECK(can::sdo_write_blocking(sdo, bus, clock, 0x1A00, 1, 0x60410010, 4) == can::SdoStatus::kDone);
  CHECK(can::sdo_write_blocking(sdo, bus, clock, 0x1A00, 0, 1, 1) == can::SdoStatus::kDone);
  CHECK(can::sdo_write_blocking(sdo, bus, clock, 0x1A00, 2, 0x60640020, 4) == can::SdoStatus::kAborted);
  CHECK(sdo.abort_code() == can::kSdoAbortUnsupportedAccess);
  CHECK(can::sdo_write_blocking(sdo, bus, clock, 0x1A00, 0, 0, 1) == can::SdoStatus::kDone);
  // An object that does not exist, or with the wrong length, cannot be mapped.
  CHECK(can::sdo_write_blocking(sdo, bus, clock, 0x1A00, 2, 0x70000020, 4) == can::SdoStatus::kAborted);
  CHECK(sdo.abort_code() == can::kSdoAbortNotMappable);
  CHECK(can::sdo_write_blocking(sdo, bus, clock, 0x1A00, 2, 0x60410020, 4) == can::SdoStatus::kAborted);
  CHECK(sdo.abort_code() == can::kSdoAbortNotMappable);
  // Read-only objects.
  CHECK(can::sdo_write_blocking(sdo, bus, clock, 0x6041, 0, 0, 2) == can::SdoStatus::kAborted);
  CHECK(sdo.abort_code() == can::kSdoAbortReadOnly);
  // NMT stop: no SDO in stopped; the node's heartbeat says so.
  bus.send(can::make_nmt_frame(can::NmtCommand::kStop, 1));
  clock.sleep_for_ns(1'000'000);
  CHECK(emu.drive().nmt_state() == can::NmtState::kStopped);
  can::SdoBlockingOptions opt;
  opt.timeout_ns = 5'000'000;
  CHECK(can::sdo_upload_blocking(sdo, bus, clock, 0x1000, 0, opt) == can::SdoStatus::kTimedOut);
  // Reset node: a boot-up again, then pre-operational.
  bus.send(can::make_nmt_frame(can::NmtCommand::kResetNode, 0));
  clock.sleep_for_ns(1'000'000);
  CHECK(emu.drive().nmt_state() == can::NmtState::kPreOperational);
  CHECK(emu.sensor().nmt_state() == can::NmtState::kPreOperational);
  // A SYNC of the wrong length is answered with EMCY 0x8240.
  bus.send(can::make_nmt_frame(can::NmtCommand::kStart, 0));
  can::CanFrame sync = can::make_sync_frame();
  sync.dlc = 3;
  while (bus.receive(f)) {
  }
  bus.send(sync);
  clock.sleep_for_ns(200'000);
  bool emcy = false;
  while (bus.receive(f)) emcy |= f.id == 0x81 && f.data[0] == 0x40 && f.data[1] == 0x82;
  CHECK(emcy);
}
