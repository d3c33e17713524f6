// Per-cycle CAN frame count and bus load at 1 Mbit/s (computed, worst-case stuffing), and the CPU cost of one
// master cycle (CanRig read + command + end_cycle) in-process.
//   Baseline for the bus load: the same 5 cyclic frames with 8-byte PDOs (a drive's factory mapping often pads
//   PDOs to 8 bytes) - what the 6-byte mappings of DESIGN section 6 save.
//   Baseline for the cycle cost: encoding and sending the two cyclic frames (RPDO1 + SYNC) by hand - the floor.
#include <benchmark/benchmark.h>

#include <memory>

#include "bikesim/can/bus_load.hpp"
#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/loopback_bus.hpp"
#include "bikesim/can/nmt.hpp"
#include "bikesim/rig/rig_emulator.hpp"

using namespace bikesim;

namespace {
void report(benchmark::State& state, const can::BusLoad& l) {
  state.counters["frames_per_cycle"] = l.frames_per_cycle;
  state.counters["bits_per_cycle"] = l.bits_per_cycle;
  state.counters["load_percent_1Mbps_1kHz"] = 100.0 * l.load_fraction;
}

void BM_BusLoad_CanRig(benchmark::State& state) {
  can::LoopbackMedium m(2);
  struct : can::Clock {
    std::uint64_t now_ns() override { return 0; }
    void sleep_for_ns(std::uint64_t) override {}
  } clock;
  can::CanRig rig(m.endpoint(0), clock, can::CanRigConfig{});
  can::BusLoad l;
  for (auto _ : state) {
    l = rig.bus_load(0.001);
    benchmark::DoNotOptimize(l);
  }
  report(state, l);
}
BENCHMARK(BM_BusLoad_CanRig);

void BM_BusLoad_Baseline8BytePdos(benchmark::State& state) {
  can::BusLoad l;
  for (auto _ : state) {
    can::BusLoadCalculator c;
    for (int i = 0; i < 4; ++i) c.add_frame(8);  // RPDO1, drive TPDO1, TPDO2, sensor TPDO1
    c.add_frame(0);                              // SYNC
    c.add_frame(1, 3 * 0.001 / 0.05);            // heartbeats
    l = c.result(1e6, 0.001);
    benchmark::DoNotOptimize(l);
  }
  report(state, l);
}
BENCHMARK(BM_BusLoad_Baseline8BytePdos);

struct SimClock final : can::Clock {
  std::uint64_t t = 1'000'000'000;
  rig::RigEmulator* emu = nullptr;
  std::uint64_t now_ns() override { return t; }
  void sleep_for_ns(std::uint64_t ns) override {
    for (std::uint64_t left = ns; left > 0;) {
      const std::uint64_t s = left < 100'000 ? left : 100'000;
      t += s;
      left -= s;
      if (emu) emu->poll(t);
    }
  }
};

void BM_MasterCycle_CanRig(benchmark::State& state) {
  can::LoopbackMedium m(2);
  SimClock clock;
  rig::RigEmulatorConfig cfg;
  rig::RigEmulator emu(m.endpoint(1), cfg, nullptr, {});
  clock.emu = &emu;
  emu.power_on(clock.t);
  can::CanRig rig(m.endpoint(0), clock, cfg.can);
  if (!rig.start() || !rig.enable()) {
    state.SkipWithError(rig.error());
    return;
  }
  for (auto _ : state) {
    hal::RigMeasurement r = rig.read();
    benchmark::DoNotOptimize(r);
    rig.command(0.5);
    rig.end_cycle(1'000'000);
    state.PauseTiming();
    clock.sleep_for_ns(1'000'000);  // the emulator answers outside the measurement
    state.ResumeTiming();
  }
}
BENCHMARK(BM_MasterCycle_CanRig);

void BM_MasterCycle_BaselineRpdoAndSync(benchmark::State& state) {
  can::LoopbackMedium m(2);
  const can::PdoMapping map = can::CanRig::drive_rpdo1_mapping();
  can::CanFrame f;
  for (auto _ : state) {
    std::int64_t v[2] = {0x0F, 24192};
    f.id = 0x201;
    can::pdo_encode(map, v, f);
    m.endpoint(0).send(f);
    m.endpoint(0).send(can::make_sync_frame());
    state.PauseTiming();
    can::CanFrame r;
    while (m.endpoint(1).receive(r)) {
    }
    state.ResumeTiming();
  }
}
BENCHMARK(BM_MasterCycle_BaselineRpdoAndSync);
}  // namespace

BENCHMARK_MAIN();
