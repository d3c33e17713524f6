#include <doctest/doctest.h>

#include <cmath>

#include "bikesim/core/kinematics.hpp"
#include "bikesim/core/units.hpp"
#include "reference_data.hpp"

using bikesim::core::kPi;
using bikesim::core::kRadPerDeg;

using namespace bikesim::core;

namespace {}

TEST_CASE("Moore geometry of the benchmark bicycle matches dtk benchmark_to_moore") {
  const auto& ref = bikesim::test::benchmark_json()["pitch"]["moore_geometry"];
  const MooreGeometry g = MooreGeometry::from_benchmark(BicycleParameters::benchmark());
  CHECK(g.d1 == doctest::Approx(ref["d1_cR"].get<double>()).epsilon(1e-14));
  CHECK(g.d2 == doctest::Approx(ref["d2_ls"].get<double>()).epsilon(1e-14));
  CHECK(g.d3 == doctest::Approx(ref["d3_cF"].get<double>()).epsilon(1e-14));
}

TEST_CASE("pitch at the two published points (benchmark.json -> pitch)") {
  const auto& points = bikesim::test::benchmark_json()["pitch"]["points"];
  const PitchSolver solver(MooreGeometry::from_benchmark(BicycleParameters::benchmark()));
  // Upright: pitch = lambda = pi/10 (oliverlee/bicycle python/pitch_constraint.py).
  const auto upright =
      solver.solve(points[0]["roll_rad"].get<double>(), points[0]["steer_rad"].get<double>(), 0.0);
  CHECK(upright.converged);
  CHECK(std::abs(upright.pitch_rad - points[0]["pitch_rad"].get<double>()) < 1e-12);
  // roll = 10 deg, steer = -5 deg (dtk pitch_from_roll_and_steer doctest).
  const auto tilted = solver.solve(points[1]["roll_deg"].get<double>() * kRadPerDeg,
                                   points[1]["steer_deg"].get<double>() * kRadPerDeg, 0.3);
  CHECK(tilted.converged);
  CHECK(std::abs(tilted.pitch_rad / kRadPerDeg - points[1]["pitch_deg"].get<double>()) < 1e-10);
}

TEST_CASE("pitch symmetry, bounded iterations and convergence over |roll|, |steer| <= 45 deg") {
  const BicycleParameters p = BicycleParameters::benchmark();
  const PitchSolver solver(MooreGeometry::from_benchmark(p), 8);
  int worst_iterations = 0;
  for (double roll = -45.0; roll <= 45.0; roll += 5.0) {
    for (double steer = -45.0; steer <= 45.0; steer += 5.0) {
      INFO("roll ", roll, " steer ", steer);
      const auto r = solver.solve(roll * kRadPerDeg, steer * kRadPerDeg, p.lambda);
      REQUIRE(r.converged);
      CHECK(r.iterations <= 8);
      CHECK(std::abs(solver.constraint(r.pitch_rad, roll * kRadPerDeg, steer * kRadPerDeg)) < 1e-12);
      const auto mirrored = solver.solve(-roll * kRadPerDeg, -steer * kRadPerDeg, p.lambda);
      CHECK(std::abs(mirrored.pitch_rad - r.pitch_rad) < 1e-12);
      worst_iterations = std::max(worst_iterations, r.iterations);
    }
  }
  CHECK(worst_iterations >= 2);  // the grid really exercises Newton's method
}

TEST_CASE(
    "warm start: a pose-rate step from the previous pitch converges in at most 3 iterations (firmware "
    "bound)") {
  const PitchSolver solver(MooreGeometry::from_benchmark(BicycleParameters::benchmark()), 3, 1e-12);
  double pitch = 0.3141592653589793;
  for (int k = 0; k < 120; ++k) {  // 1 s at 120 Hz of a 0.5 Hz weave with 20 deg roll and 10 deg steer
    const double t = k / 120.0;
    const double roll = 20.0 * kRadPerDeg * std::sin(kPi * t), steer = 10.0 * kRadPerDeg * std::cos(kPi * t);
    const auto r = solver.solve(roll, steer, pitch);
    CHECK(r.converged);
    pitch = r.pitch_rad;
  }
}

TEST_CASE("rear contact: straight line at zero yaw, quarter circle at constant yaw rate") {
  RearContact p;
  for (int k = 0; k < 1000; ++k) p = integrate_rear_contact(p, 5.0, 0.0, 0.001);
  CHECK(p.x_m == doctest::Approx(5.0).epsilon(1e-12));
  CHECK(p.y_m == 0.0);
  // Yaw rate omega = v / radius; after a quarter turn the rear contact is at (R, R) (Euler error O(dt)).
  const double v = 5.0, radius = 10.0, dt = 1e-5;
  const int steps = static_cast<int>(std::round((kPi / 2.0) * radius / v / dt));
  RearContact q;
  for (int k = 0; k < steps; ++k) q = integrate_rear_contact(q, v, v / radius * k * dt, dt);
  CHECK(q.x_m == doctest::Approx(radius).epsilon(1e-4));
  CHECK(q.y_m == doctest::Approx(radius).epsilon(1e-4));
}
