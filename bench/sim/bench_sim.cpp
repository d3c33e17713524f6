// One 1 ms cycle of the simulated rig. Baselines in the same run:
//  - BM_SimulatorStepOnly: core::SimulatorStep alone (the model + Kalman filter that the loop runs anyway);
//  - BM_PhysicalRig/10000: the physics at the lowest allowed sub-step rate (10 kHz) vs the default 20 kHz.
// The real-time multiple of a cycle is 1 ms / (time per cycle); counters report it as "x_realtime".
#include <benchmark/benchmark.h>

#include <cmath>

#include "bikesim/core/simulator_step.hpp"
#include "bikesim/sim/virtual_rig.hpp"

using namespace bikesim;
using namespace bikesim::sim;

namespace {
constexpr std::uint64_t kPeriodNs = 1'000'000;

void set_realtime_counter(benchmark::State& state) {
  state.counters["x_realtime"] =
      benchmark::Counter(1e-3 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

core::Vector5 x0() {
  core::Vector5 x;
  x << 0.0, 0.1, 0.05, 0.0, 0.0;
  return x;
}

void BM_SimulatorStepOnly(benchmark::State& state) {
  core::SimulatorStep step(core::BicycleParameters::benchmark(), core::SimulatorConfig{});
  step.reset(x0(), 5.0);
  double delta = 0.05;
  for (auto _ : state) {
    const auto& out = step.step({0.0, delta, 5.0, 0.0, 0.0});
    delta += 1e-3 * out.x[core::kSteerRate];
    benchmark::DoNotOptimize(out);
  }
  set_realtime_counter(state);
}
BENCHMARK(BM_SimulatorStepOnly);

void BM_PhysicalRig(benchmark::State& state) {
  VirtualRigConfig cfg;
  cfg.sub_step_rate_hz = static_cast<double>(state.range(0));
  PhysicalRig rig(cfg);
  rig.drive().enable(0.0);
  std::uint64_t k = 0;
  for (auto _ : state) {
    rig.drive().set_command(0.5 * std::sin(1e-3 * static_cast<double>(k++)));
    rig.advance(kPeriodNs, 0.1);
    benchmark::DoNotOptimize(rig.sensors());
  }
  set_realtime_counter(state);
}
BENCHMARK(BM_PhysicalRig)->Arg(10000)->Arg(20000);

// The rear-wheel speed estimator alone (32-sample FOAW at constant speed: the full O(N^2) window check every
// cycle).
void BM_Foaw(benchmark::State& state) {
  core::FoawEstimator foaw(32, 3.0);
  double k = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(foaw.update(std::floor(k * 16.7), 1e-3));
    k += 1.0;
  }
}
BENCHMARK(BM_Foaw);

void BM_VirtualRigClosedLoopCycle(benchmark::State& state) {
  VirtualRigConfig cfg;
  cfg.rider.kind = RiderConfig::Kind::kBalance;
  VirtualRig rig(cfg, std::make_unique<BalanceRider>(cfg.rider));
  rig.start();
  rig.enable_now();
  core::SimulatorStep step(core::BicycleParameters::benchmark(), core::SimulatorConfig{});
  step.reset(x0(), 3.0);
  for (auto _ : state) {
    const auto m = rig.read();
    const auto& out = step.step({m.steer_torque_Nm, m.steer_angle_rad, 3.0, 0.0, 0.0});
    rig.command(out.steer_rate_command_radps);
    hal::Rig::VirtualView v;
    v.roll_rad = out.x[core::kRoll];
    v.roll_rate_radps = out.x[core::kRollRate];
    rig.present(v);
    rig.end_cycle(kPeriodNs);
  }
  set_realtime_counter(state);
}
BENCHMARK(BM_VirtualRigClosedLoopCycle);
}  // namespace
BENCHMARK_MAIN();
