#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>

#include "allocation_counter.hpp"
#include "bikesim/core/discretization.hpp"
#include "bikesim/core/state_space.hpp"
#include "reference_data.hpp"

using namespace bikesim::core;
using bikesim::test::benchmark_json;
using bikesim::test::json_matrix;
using bikesim::test::relative_error;

namespace {

// Independent check: the Taylor series of exp, summed in long double on dynamic matrices until the terms
// vanish.
Eigen::MatrixXd taylor_exponential(const Eigen::MatrixXd& X) {
  using MatrixXl = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const MatrixXl Xl = X.cast<long double>();
  MatrixXl sum = MatrixXl::Identity(X.rows(), X.cols());
  MatrixXl term = sum;
  for (int k = 1; k < 200; ++k) {
    term = term * Xl / static_cast<long double>(k);
    sum += term;
    if (term.cwiseAbs().maxCoeff() < 1e-30L) break;
  }
  return sum.cast<double>();
}

}  // namespace

TEST_CASE("ZOH Ad, Bd match the references at dt = 5 ms for v = 1 and 5 m/s (g = 9.80665)") {
  const auto& ref = benchmark_json()["state_space_references"];
  BicycleParameters p;
  p.g = ref["g"].get<double>();
  const StateSpace ss(p);
  const double dt = ref["dt_discrete"].get<double>();
  for (const auto& [suffix, v] : {std::pair{"v1", 1.0}, std::pair{"v5", 5.0}}) {
    INFO("speed ", v);
    const DiscreteSystem d = discretize_zoh(ss.A(v), ss.B(), dt);
    CHECK(relative_error(d.Ad, json_matrix<5, 5>(ref[std::string("Ad_") + suffix])) <= 1e-12);
    CHECK(relative_error(d.Bd, json_matrix<5, 2>(ref[std::string("Bd_") + suffix])) <= 1e-12);
  }
}

TEST_CASE("ZOH agrees with an independent Taylor series at 1 ms and 5 ms for speeds 0..10 m/s") {
  const StateSpace ss(BicycleParameters::benchmark());
  for (double dt : {0.001, 0.005}) {
    for (double v = 0.0; v <= 10.0; v += 0.5) {
      Matrix7 X = Matrix7::Zero();
      X.topLeftCorner<5, 5>() = ss.A(v) * dt;
      X.topRightCorner<5, 2>() = ss.B() * dt;
      const Eigen::MatrixXd expected = taylor_exponential(X);
      INFO("v ", v, " dt ", dt);
      CHECK(relative_error(matrix_exponential(X), expected) <= 1e-14);
    }
  }
}

TEST_CASE(
    "matrix_exponential with scaling and squaring: a rotation generator of norm 10 and exp(X) exp(-X) = I") {
  Matrix7 X = Matrix7::Zero();
  const double theta = 10.0;
  X(0, 1) = theta;
  X(1, 0) = -theta;
  X(2, 2) = -3.0;
  const Matrix7 E = matrix_exponential(X);
  CHECK(E(0, 0) == doctest::Approx(std::cos(theta)).epsilon(1e-13));
  CHECK(E(0, 1) == doctest::Approx(std::sin(theta)).epsilon(1e-13));
  CHECK(E(1, 0) == doctest::Approx(-std::sin(theta)).epsilon(1e-13));
  CHECK(E(2, 2) == doctest::Approx(std::exp(-3.0)).epsilon(1e-13));
  CHECK(E(3, 3) == doctest::Approx(1.0).epsilon(1e-14));

  const StateSpace ss(BicycleParameters::benchmark());
  Matrix7 Y = Matrix7::Zero();
  Y.topLeftCorner<5, 5>() = ss.A(2.0) * 0.5;  // ||Y||_1 well above theta_13: needs squaring
  Y.topRightCorner<5, 2>() = ss.B() * 0.5;
  CHECK((matrix_exponential(Y) * matrix_exponential(-Y) - Matrix7::Identity()).cwiseAbs().maxCoeff() < 1e-10);
}

TEST_CASE("discretize_zoh does not allocate (fixed-size matrices)") {
  const StateSpace ss(BicycleParameters::benchmark());
  DiscreteSystem sink{};
  bikesim::test::AllocationCounter counter;
  for (int i = 0; i < 100; ++i) sink = discretize_zoh(ss.A(0.1 * i), ss.B(), 0.001);
  CHECK(counter.allocations() == 0);
  CHECK(sink.Ad(0, 0) == 1.0);
}
