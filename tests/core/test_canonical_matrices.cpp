#include <doctest/doctest.h>

#include "bikesim/core/canonical_matrices.hpp"
#include "bikesim/core/state_space.hpp"
#include "reference_data.hpp"

using namespace bikesim::core;
using bikesim::test::benchmark_json;
using bikesim::test::json_matrix;
using bikesim::test::relative_error;

TEST_CASE("M, C1, K0, K2 computed from the parameters match Meijaard et al. (2007) eq. 5.3-5.4") {
  const auto& ref = benchmark_json()["matrices"];
  const CanonicalMatrices m = canonical_matrices(BicycleParameters::benchmark());
  // The published values carry 14 decimals; every entry must agree to 1e-12 of its own size (zeros exactly).
  auto check_entrywise = [](const Matrix2& computed, const Matrix2& published, const char* name) {
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 2; ++k) {
        INFO(name, "[", i, "][", k, "] computed ", computed(i, k), " published ", published(i, k));
        if (published(i, k) == 0.0) {
          CHECK(std::abs(computed(i, k)) < 1e-15);
        } else {
          CHECK(std::abs(computed(i, k) - published(i, k)) <= 1e-12 * std::abs(published(i, k)));
        }
      }
  };
  check_entrywise(m.M, json_matrix<2, 2>(ref["M"]), "M");
  check_entrywise(m.C1, json_matrix<2, 2>(ref["C1"]), "C1");
  check_entrywise(m.K0, json_matrix<2, 2>(ref["K0"]), "K0");
  check_entrywise(m.K2, json_matrix<2, 2>(ref["K2"]), "K2");
}

TEST_CASE("A(v), B match the state-space references at v = 1, 3, 5 m/s (g = 9.80665)") {
  const auto& ref = benchmark_json()["state_space_references"];
  BicycleParameters p;
  p.g = ref["g"].get<double>();
  const StateSpace ss(p);
  for (const auto& [key, v] : {std::pair{"A_v1", 1.0}, std::pair{"A_v3", 3.0}, std::pair{"A_v5", 5.0}}) {
    INFO(key);
    CHECK(relative_error(ss.A(v), json_matrix<5, 5>(ref[key])) <= 1e-12);
  }
  CHECK(relative_error(ss.B(), json_matrix<5, 2>(ref["B"])) <= 1e-12);
}

TEST_CASE("the 4x4 roll/steer A at v = 5, g = 9.81 matches dtk's 8-decimal doctest") {
  const auto& ref = benchmark_json()["state_space_references"]["dtk_A_g9.81_v5_8dec"];
  const StateSpace ss(BicycleParameters::benchmark());
  CHECK((ss.A_roll_steer(5.0) - json_matrix<4, 4>(ref["A"])).cwiseAbs().maxCoeff() < 5e-9);
}
