// Per-cycle CAN frame count and bus load at 1 Mbit/s (computed, worst-case stuffing), and the CPU cost of one
// master cycle (CanRig read + command + end_cycle) in-process.
//   Baseline for the bus load: the same 5 cyclic frames with 8-byte PDOs (a drive's factory mapping often
//   pads PDOs to 8 bytes) - what the 6-byte mappings of docs/design.md §6 save. Baseline for the cycle cost:
//   the same frames in and out, decoded and encoded by hand - the floor.
#include <benchmark/benchmark.h>

#include <memory>

#include "bikesim/can/bus_load.hpp"
#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/nmt.hpp"
#include "bikesim/can/testing/loopback_bus.hpp"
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
  rig::RigEmulator* emu = nullptr;  // pumped while sleeping (boot); null afterwards: time stands still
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

// One master cycle: the nodes' answers arrive, then read() + command() + end_cycle() (RPDO1 + SYNC +
// heartbeat). The emulator only boots the rig; during the measurement the answers are injected (no emulator
// cost inside).
void BM_MasterCycle_CanRig(benchmark::State& state) {
  can::LoopbackMedium m(2);
  SimClock clock;
  rig::RigEmulatorConfig cfg;
  rig::RigEmulator emu(m.endpoint(1), cfg, nullptr, {});
  clock.emu = &emu;
  emu.power_on(clock.t);
  can::CanRig rig(m.endpoint(0), clock, cfg.can);
  if (!rig.start() || !rig.enable_blocking()) {
    state.SkipWithError(rig.error().c_str());
    return;
  }
  clock.emu = nullptr;
  can::CanFrame drain;
  while (m.endpoint(1).receive(drain)) {
  }
  const can::PdoMapping s1 = rig.sensor_tpdo1_mapping();
  can::CanFrame answers[3];
  std::int64_t d1[2] = {0x0237, 1000}, d2[2] = {24192, 50}, sv[2] = {12, 4567};
  answers[0].id = 0x181;
  can::pdo_encode(can::CanRig::drive_tpdo1_mapping(), d1, answers[0]);
  answers[1].id = 0x281;
  can::pdo_encode(can::CanRig::drive_tpdo2_mapping(), d2, answers[1]);
  answers[2].id = 0x182;
  can::pdo_encode(s1, sv, answers[2]);
  for (auto _ : state) {
    for (const auto& a : answers) m.endpoint(1).send(a);
    hal::RigMeasurement r = rig.read();
    benchmark::DoNotOptimize(r);
    rig.command(0.5);
    rig.end_cycle(1'000'000);
    while (m.endpoint(1).receive(drain)) {
    }
  }
  if (rig.status() != hal::RigStatus::kEnabled) state.SkipWithError(rig.error().c_str());
}
BENCHMARK(BM_MasterCycle_CanRig);

// Floor: the same frames in and out, decoded and encoded by hand (no health checks, no state machine).
void BM_MasterCycle_BaselineByHand(benchmark::State& state) {
  can::LoopbackMedium m(2);
  const can::PdoMapping rp = can::CanRig::drive_rpdo1_mapping(false), t1 = can::CanRig::drive_tpdo1_mapping(),
                        t2 = can::CanRig::drive_tpdo2_mapping();
  can::CanFrame answers[3];
  std::int64_t d1[2] = {0x0237, 1000}, d2[2] = {24192, 50}, sv[2] = {12, 4567};
  answers[0].id = 0x181;
  can::pdo_encode(t1, d1, answers[0]);
  answers[1].id = 0x281;
  can::pdo_encode(t2, d2, answers[1]);
  answers[2].id = 0x182;
  can::pdo_encode(t2, sv, answers[2]);
  can::CanFrame f, drain;
  std::int64_t v[2];
  for (auto _ : state) {
    for (const auto& a : answers) m.endpoint(1).send(a);
    while (m.endpoint(0).receive(f)) {
      can::pdo_decode(f.id == 0x181 ? t1 : t2, f, v);
      benchmark::DoNotOptimize(v);
    }
    std::int64_t out[2] = {0x0F, 12096};
    f.id = 0x201;
    can::pdo_encode(rp, out, f);
    m.endpoint(0).send(f);
    m.endpoint(0).send(can::make_sync_frame());
    while (m.endpoint(1).receive(drain)) {
    }
  }
}
BENCHMARK(BM_MasterCycle_BaselineByHand);
}  // namespace

BENCHMARK_MAIN();
