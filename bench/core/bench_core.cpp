// Cost of the per-cycle math against the 1 ms budget of the loop: one Algorithm-1 step (fixed speed, and with
// a new speed every cycle, i.e. a fresh ZOH discretization), the discretization alone, and one pitch solve.
#include <benchmark/benchmark.h>

#include <cmath>

#include "bikesim/core/discretization.hpp"
#include "bikesim/core/kinematics.hpp"
#include "bikesim/core/simulator_step.hpp"
#include "fig3_initial_state.hpp"

using namespace bikesim::core;
using bikesim::test::fig3_x0;

namespace {

// One Algorithm-1 step at 5 m/s; with a speed swing the speed changes every cycle (a fresh ZOH
// discretization).
void BM_SimulatorStep(benchmark::State& state, double speed_swing_mps) {
  SimulatorStep step(BicycleParameters::benchmark(), SimulatorConfig{});
  step.reset(fig3_x0(), 5.0);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    benchmark::DoNotOptimize(step.step(
        {0.01 * std::sin(t), step.last().x(kSteer), 5.0 + speed_swing_mps * std::sin(t), 0.0, 0.0}));
  }
}
BENCHMARK_CAPTURE(BM_SimulatorStep, FixedSpeed, 0.0);
BENCHMARK_CAPTURE(BM_SimulatorStep, NewSpeedEveryCycle, 0.1);

void BM_DiscretizeZoh(benchmark::State& state) {
  const StateSpace ss(BicycleParameters::benchmark());
  double v = 4.0;
  for (auto _ : state) {
    v = v > 6.0 ? 4.0 : v + 1e-3;
    benchmark::DoNotOptimize(discretize_zoh(ss.A(v), ss.B(), 0.001));
  }
}
BENCHMARK(BM_DiscretizeZoh);

void BM_PitchSolve_WarmStart(benchmark::State& state) {
  const PitchSolver solver(MooreGeometry::from_benchmark(BicycleParameters::benchmark()), 3, 1e-12);
  double pitch = 0.3141592653589793, t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 120.0;
    const auto r = solver.solve(0.3 * std::sin(t), 0.2 * std::cos(t), pitch);
    pitch = r.pitch_rad;
    benchmark::DoNotOptimize(pitch);
  }
}
BENCHMARK(BM_PitchSolve_WarmStart);

}  // namespace

BENCHMARK_MAIN();
