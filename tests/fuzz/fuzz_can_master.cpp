// Fuzz target: CAN input to the master. CanRig (with its SDO clients) boots against the rig emulator over the
// in-process loopback bus, in virtual time; a third endpoint on the same bus sends the fuzzer's frames,
// during the boot (SDO transfers, boot-up waits) or between the 1 kHz cycles of the running rig. Besides
// crashes and sanitizer reports, a finding is a master that commands a non-zero velocity while not enabled,
// one beyond the configured steer-rate limit, or one that still drives after disable().
//
// Input: byte 0 = options (bit 0: inject during the boot); then records of
//   [id: 2 bytes LE; bit 15 set = one of the ids the master listens to] [len: bits 0-3 dlc (mod 9), bit 4
//   RTR,
//    bits 5-7 cycles to run before the frame] [dlc data bytes].
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "../can/in_process_rig.hpp"
#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/testing/loopback_bus.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "fuzz_check.hpp"

using namespace bikesim;

namespace {
constexpr std::uint64_t kPeriod_ns = 1'000'000;
constexpr int kMaxCycles = 3000;

struct FrameStream {
  const std::uint8_t* p;
  std::size_t n;
  bool next(can::CanFrame& f, int& wait_cycles) {
    if (n < 3) return false;
    static constexpr std::uint32_t kIds[16] = {0x581, 0x582, 0x701, 0x702, 0x081, 0x082, 0x181, 0x281,
                                               0x182, 0x000, 0x080, 0x601, 0x602, 0x201, 0x381, 0x282};
    const unsigned v = p[0] | (unsigned{p[1]} << 8);
    f = can::CanFrame{};
    f.id = (v & 0x8000u) != 0 ? kIds[v % 16] : (v & 0x7FFu);
    f.dlc = static_cast<std::uint8_t>((p[2] & 0x0F) % 9);
    f.rtr = (p[2] & 0x10) != 0;
    wait_cycles = p[2] >> 5;
    p += 3;
    n -= 3;
    for (std::uint8_t i = 0; i < f.dlc && n > 0; ++i, ++p, --n) f.data[i] = *p;
    return true;
  }
};

struct Bus : test::InProcessRig {
  can::LoopbackEndpoint& fuzzer = medium.endpoint(2);

  Bus() : InProcessRig(false, 3) { power_on(); }
  void check_command() const {
    const std::int32_t limit = rig->velocity_units_from_radps(ecfg.can.max_steer_rate_radps);
    const std::int32_t u = rig->target_velocity_units();
    FUZZ_CHECK(u <= (limit < 0 ? -limit : limit) && u >= -(limit < 0 ? -limit : limit));
    if (rig->status() != hal::RigStatus::kEnabled) FUZZ_CHECK(u == 0);
  }
  void cycle(double rate_radps) {
    (void)rig->read();
    rig->command(rate_radps);
    rig->end_cycle(kPeriod_ns);
    check_command();
    clock.sleep_for_ns(kPeriod_ns);
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool during_boot = (data[0] & 1) != 0;
  FrameStream frames{data + 1, size - 1};
  Bus b;
  can::CanFrame f;
  int wait = 0;
  if (during_boot) {
    // Every 100 us of virtual boot time: the emulator answers, then the fuzzer's next frame goes out.
    b.clock.pump = [&](std::uint64_t t) {
      b.emu->poll(t);
      if (frames.next(f, wait)) (void)b.fuzzer.send(f);
    };
  } else {
    b.clock.pump = [&](std::uint64_t t) { b.emu->poll(t); };
  }
  const bool started = b.rig->start() && b.rig->enable_blocking();
  if (!during_boot) FUZZ_CHECK(started);  // an undisturbed boot must succeed
  b.clock.pump = [&](std::uint64_t t) { b.emu->poll(t); };
  int cycles = 0;
  while (cycles < kMaxCycles && frames.next(f, wait)) {
    for (int k = 0; k <= wait; ++k, ++cycles) b.cycle(0.5);
    (void)b.fuzzer.send(f);
  }
  for (int k = 0; k < 20; ++k) b.cycle(0.5);
  b.rig->request_disable(false);
  for (int k = 0; k < 5; ++k) {
    b.cycle(0.5);
    FUZZ_CHECK(b.rig->status() != hal::RigStatus::kEnabled && b.rig->target_velocity_units() == 0);
  }
  return 0;
}
