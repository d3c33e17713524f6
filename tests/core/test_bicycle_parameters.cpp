#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "bikesim/core/bicycle_parameters.hpp"
#include "reference_data.hpp"

using bikesim::core::BicycleParameters;

TEST_CASE("benchmark parameters equal Meijaard et al. (2007) Table 1 as transcribed in benchmark.json") {
  const auto& values = bikesim::test::benchmark_json()["parameters"]["values"];
  const BicycleParameters p = BicycleParameters::benchmark();
  CHECK(BicycleParameters::fields().size() == values.size());
  for (const auto& f : BicycleParameters::fields()) {
    INFO("parameter ", f.name);
    REQUIRE(values.contains(std::string(f.name)));
    CHECK(p.*(f.member) == values[std::string(f.name)].get<double>());
  }
  CHECK_NOTHROW(p.check());
}

TEST_CASE("check names the offending parameter") {
  auto message_for = [](auto mutate) -> std::string {
    BicycleParameters p;
    mutate(p);
    try {
      p.check();
    } catch (const bikesim::core::InvalidParameters& e) {
      return e.what();
    }
    FAIL("check() accepted an invalid parameter set");
    return {};
  };
  CHECK(message_for([](BicycleParameters& p) { p.mB = -1.0; }).find("'mB'") != std::string::npos);
  CHECK(message_for([](BicycleParameters& p) { p.w = 0.0; }).find("'w'") != std::string::npos);
  CHECK(message_for([](BicycleParameters& p) {
          p.IHxz = std::numeric_limits<double>::quiet_NaN();
        }).find("'IHxz'") != std::string::npos);
  CHECK(message_for([](BicycleParameters& p) { p.lambda = 2.0; }).find("'lambda'") != std::string::npos);
  CHECK(message_for([](BicycleParameters& p) { p.IRyy = 1.0; }).find("'IRyy'") != std::string::npos);
  // An x-z inertia that is not positive definite.
  CHECK(message_for([](BicycleParameters& p) { p.IBxz = 10.0; }).find("body B") != std::string::npos);
  // Triangle inequality: Iyy larger than the sum of the other two principal moments.
  CHECK(message_for([](BicycleParameters& p) { p.IHyy = 1.0; }).find("triangle") != std::string::npos);
}
