#include <doctest/doctest.h>

#include <Eigen/LU>

#include "bikesim/core/stability.hpp"
#include "reference_data.hpp"

using namespace bikesim::core;

TEST_CASE("weave and capsize speeds of the benchmark bicycle (Meijaard et al. 2007, section 5, g = 9.81)") {
  const auto& ref = bikesim::test::benchmark_json()["critical_speeds"];
  BicycleParameters p;
  p.g = ref["g"].get<double>();
  const StateSpace ss(p);
  const auto speeds = critical_speeds(ss);
  REQUIRE(speeds.has_value());
  CHECK(std::abs(speeds->weave_mps - ref["v_w_weave_speed_mps"].get<double>()) < 1e-9);
  CHECK(std::abs(speeds->capsize_mps - ref["v_c_capsize_speed_mps"].get<double>()) < 1e-9);
}

TEST_CASE(
    "eigenvalues: unstable below the weave speed, stable in the self-stable range, unstable above capsize") {
  const StateSpace ss(BicycleParameters::benchmark());
  CHECK(max_real_eigenvalue(ss, 3.0) > 0.0);
  CHECK(max_real_eigenvalue(ss, 5.0) < 0.0);
  CHECK(max_real_eigenvalue(ss, 7.0) > 0.0);
  // At 5 m/s the weave mode is an oscillatory pair (Meijaard 2007, Fig. 3): two complex-conjugate
  // eigenvalues.
  const auto ev = roll_steer_eigenvalues(ss, 5.0);
  int complex_count = 0;
  for (const auto& e : ev) complex_count += std::abs(e.imag()) > 1e-9 ? 1 : 0;
  CHECK(complex_count == 2);
  // Eigenvalues are those of A: det(A - lambda I) ~ 0 for each.
  for (const auto& e : ev) {
    const Eigen::Matrix4cd shifted =
        ss.A_roll_steer(5.0).cast<std::complex<double>>() - e * Eigen::Matrix4cd::Identity();
    CHECK(std::abs(shifted.determinant()) < 1e-8);
  }
}

TEST_CASE("a bicycle without trail has no self-stable range") {
  BicycleParameters p;
  p.c = 0.0;
  p.lambda = 0.0;
  CHECK_FALSE(critical_speeds(StateSpace(p)).has_value());
}
