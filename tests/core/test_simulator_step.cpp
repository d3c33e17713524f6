#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "allocation_counter.hpp"
#include "bikesim/core/simulator_step.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/core/whipple_integrator.hpp"
#include "fig3_initial_state.hpp"

using bikesim::core::kRadPerDeg;

using namespace bikesim::core;
using bikesim::test::fig3_x0;

namespace {

// An ideal rig: the handlebars follow the rate command exactly and the hands-off rider applies no torque, so
// the torque sensor measures only the upper assembly's inertial torque, T_S = I_u delta'' (seed eq. 2 with
// T_delta = 0).
struct IdealRig {
  double angle = 0.0, rate = 0.0, torque = 0.0;
  void apply(double command, double inertia, double dt) {
    torque = inertia * (command - rate) / dt;
    angle += 0.5 * (rate + command) * dt;
    rate = command;
  }
};

}  // namespace

TEST_CASE("eq. 3-4: the virtual steer torque uses A(v^-) and x^- of the previous cycle") {
  SimulatorStep step(BicycleParameters::benchmark(), SimulatorConfig{});
  step.reset(fig3_x0(), 5.0);
  const Vector5 x_prior = step.filter().x();
  const double expected = 0.0413 * step.model().A(5.0).row(kSteerRate).dot(x_prior) - 0.7;
  const StepOutput& out = step.step({0.7, x_prior(kSteer), 5.0, 0.0, 0.0});
  CHECK(out.u(kSteerTorque) == doctest::Approx(expected).epsilon(1e-14));
  CHECK(out.u(kRollTorque) == 0.0);
}

TEST_CASE("with an ideal rig and no rider the simulator reproduces the Whipple model (Fig. 3a vs 3b)") {
  const BicycleParameters p = BicycleParameters::benchmark();
  SimulatorConfig cfg;
  cfg.max_steer_accel_radps2 = 1e9;  // the ideal rig has no acceleration limit
  SimulatorStep step(p, cfg);
  step.reset(fig3_x0(), 5.0);
  WhippleIntegrator whipple(p, 5.0, cfg.dt_s, fig3_x0());
  IdealRig rig{fig3_x0()(kSteer), fig3_x0()(kSteerRate), 0.0};
  double sum_sq_roll = 0.0, sum_sq_steer = 0.0;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    const StepOutput& out = step.step({rig.torque, rig.angle, 5.0, 0.0, 0.0});
    rig.apply(out.steer_rate_command_radps, cfg.upper_assembly_inertia_kgm2, cfg.dt_s);
    whipple.step();
    sum_sq_roll += std::pow(out.x(kRoll) - whipple.x()(kRoll), 2);
    sum_sq_steer += std::pow(out.x(kSteer) - whipple.x()(kSteer), 2);
  }
  const double rms_roll_deg = std::sqrt(sum_sq_roll / n) / kRadPerDeg;
  const double rms_steer_deg = std::sqrt(sum_sq_steer / n) / kRadPerDeg;
  MESSAGE("ideal rig vs Whipple: RMS roll ", rms_roll_deg, " deg, steer ", rms_steer_deg, " deg");
  // The remaining difference is the one-cycle lag of eq. 3 (A(v^-) x^-) and the measurement update: well
  // below the 1 deg resolution of the paper's Fig. 3.
  CHECK(rms_roll_deg < 0.5);
  CHECK(rms_steer_deg < 0.5);
  // Both decay (5 m/s is inside the self-stable range; the slow capsize mode dominates after the weave has
  // died out).
  CHECK(std::abs(whipple.x()(kRoll)) < 0.5 * fig3_x0()(kRoll));
  CHECK(std::abs(step.last().x(kRoll) - whipple.x()(kRoll)) < 1.0 * kRadPerDeg);
}

TEST_CASE("the steer-rate command respects the rate and acceleration limits") {
  SimulatorConfig cfg;
  cfg.max_steer_rate_radps = 1.0;
  cfg.max_steer_accel_radps2 = 100.0;
  SimulatorStep step(BicycleParameters::benchmark(), cfg);
  Vector5 x0 = fig3_x0();
  x0(kSteerRate) = 5.0;
  step.reset(x0, 5.0);
  const StepOutput& first = step.step({0.0, x0(kSteer), 5.0, 0.0, 0.0});
  CHECK(first.command_limited);
  CHECK(first.steer_rate_command_radps == doctest::Approx(0.1));  // 100 rad/s^2 * 1 ms from 0
  double previous = first.steer_rate_command_radps;
  for (int k = 0; k < 50; ++k) {
    const StepOutput& out = step.step({0.0, step.last().x(kSteer), 5.0, 0.0, 0.0});
    CHECK(std::abs(out.steer_rate_command_radps) <= 1.0);
    CHECK(std::abs(out.steer_rate_command_radps - previous) <= 0.1 + 1e-12);
    previous = out.steer_rate_command_radps;
  }
}

TEST_CASE("SimulatorStep is deterministic and allocation-free over 10 000 steps with a changing speed") {
  const BicycleParameters p = BicycleParameters::benchmark();
  SimulatorStep a(p, SimulatorConfig{});
  SimulatorStep b(p, SimulatorConfig{});
  a.reset(fig3_x0(), 5.0);
  b.reset(fig3_x0(), 5.0);
  std::vector<double> trace_a(10000), trace_b(10000);
  {
    bikesim::test::AllocationCounter counter;
    for (int k = 0; k < 10000; ++k) {
      // Speed changes every cycle, so Ad, Bd are recomputed every cycle (worst case).
      const StepInput in{0.01 * std::sin(k * 0.01), a.last().x(kSteer), 4.0 + 0.001 * (k % 1000), 0.0, 0.0};
      trace_a[static_cast<std::size_t>(k)] = a.step(in).x(kRoll);
    }
    CHECK(counter.allocations() == 0);
  }
  for (int k = 0; k < 10000; ++k) {
    const StepInput in{0.01 * std::sin(k * 0.01), b.last().x(kSteer), 4.0 + 0.001 * (k % 1000), 0.0, 0.0};
    trace_b[static_cast<std::size_t>(k)] = b.step(in).x(kRoll);
  }
  CHECK(std::memcmp(trace_a.data(), trace_b.data(), trace_a.size() * sizeof(double)) == 0);
}

TEST_CASE("the allocation counter itself sees allocations (so the zero above can fail)") {
  bikesim::test::AllocationCounter counter;
  std::vector<double>* v = new std::vector<double>(16);
  CHECK(counter.allocations() >= 2);
  delete v;
}
