#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cstring>
#include <random>

#include "bikesim/core/discretization.hpp"
#include "bikesim/core/kalman_filter.hpp"
#include "bikesim/core/state_space.hpp"
#include "bikesim/core/units.hpp"

using bikesim::core::kRadPerDeg;

using namespace bikesim::core;

namespace {

// Textbook Riccati recursion (no Joseph form), written out independently of KalmanFilter.
Matrix5x2 steady_state_gain(const Matrix5& Ad, const Matrix5& Q, const Matrix2& R, int iterations) {
  const Matrix2x5 C = KalmanFilter::C();
  Matrix5 P = Matrix5::Identity();
  Matrix5x2 K = Matrix5x2::Zero();
  for (int i = 0; i < iterations; ++i) {
    const Matrix5 P_prior = Ad * P * Ad.transpose() + Q;
    K = P_prior * C.transpose() * (C * P_prior * C.transpose() + R).inverse();
    P = (Matrix5::Identity() - K * C) * P_prior;
  }
  return K;
}

}  // namespace

TEST_CASE("Q and R follow the firmware's formulas (rig-facts.md)") {
  const double deg = bikesim::core::kRadPerDeg;
  const Matrix5 Q = process_noise(10.0, 0.001);
  CHECK(Q(0, 0) == doctest::Approx(10.0 * 0.01 * deg * deg * 0.001).epsilon(1e-15));
  CHECK(Q(1, 3) == doctest::Approx(10.0 * 0.01 * deg * deg * 0.001 * 0.001 / 2.0).epsilon(1e-15));
  CHECK(Q(4, 4) == doctest::Approx(10.0 * 0.01 * deg * deg * 1e-9 / 3.0).epsilon(1e-15));
  CHECK(Q(0, 1) == 0.0);
  CHECK((Q - Q.transpose()).cwiseAbs().maxCoeff() == 0.0);
  const Matrix2 R = measurement_noise(1.0);
  CHECK(R(0, 0) == doctest::Approx(0.1 * deg).epsilon(1e-15));
  CHECK(R(1, 1) == doctest::Approx(0.008 * deg).epsilon(1e-15));
}

TEST_CASE(
    "3 s of priming at v = 5 m/s, dt = 1 ms, q = 10, r = 1 reaches the steady-state gain to 2e-9 "
    "(rig-facts.md)") {
  const StateSpace ss(BicycleParameters::benchmark());
  const double dt = 0.001;
  const DiscreteSystem d = discretize_zoh(ss.A(5.0), ss.B(), dt);
  const Matrix5 Q = process_noise(10.0, dt);
  const Matrix2 R = measurement_noise(1.0);
  KalmanFilter kf(Q, R);
  kf.prime_covariance(d.Ad, 3000);
  const Matrix5x2 K_ss = steady_state_gain(d.Ad, Q, R, 200000);
  // rig-facts.md reports the primed gain within ~2e-9 (absolute) of the DARE gain; we measure 2.3e-9 here:
  // the remaining convergence of the Riccati recursion after 3000 steps. A wrong Q, R or recursion is off by
  // orders more.
  CHECK((kf.gain() - K_ss).cwiseAbs().maxCoeff() < 3e-9);
  // P stays symmetric positive definite.
  CHECK((kf.P() - kf.P().transpose()).cwiseAbs().maxCoeff() < 1e-18);
  CHECK(Eigen::SelfAdjointEigenSolver<Matrix5>(kf.P()).eigenvalues().minCoeff() > 0.0);
}

TEST_CASE("the filter recovers the unmeasured roll from noisy steer measurements") {
  // Truth: the Whipple model at 5 m/s from a tilted state; the filter starts at zero and sees only steer +
  // noise.
  const StateSpace ss(BicycleParameters::benchmark());
  const double dt = 0.001;
  const DiscreteSystem d = discretize_zoh(ss.A(5.0), ss.B(), dt);
  KalmanFilter kf(process_noise(10.0, dt), measurement_noise(1.0));
  kf.prime_covariance(d.Ad, 3000);
  Vector5 truth;
  truth << 0.0, 0.2, 0.1, 0.3, 0.5;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-4);
  double initial_error = std::abs(kf.x()(kRoll) - truth(kRoll));
  for (int k = 0; k < 1000; ++k) {
    const double yaw_pseudo = kf.x()(kYaw);
    truth = d.Ad * truth;
    kf.predict(d.Ad, d.Bd, Vector2::Zero());
    kf.update(Vector2(yaw_pseudo, truth(kSteer) + noise(rng)));
  }
  // After 1 s the roll estimate error is a small fraction of the initial one.
  CHECK(std::abs(kf.x()(kRoll) - truth(kRoll)) < 0.05 * initial_error);
}

namespace {

// predict + update written out with the formulas of KalmanFilter, recomputed at every step.
struct RecomputedFilter {
  Matrix5 Q, P = Matrix5::Identity();
  Matrix2 R;
  Vector5 x = Vector5::Zero();
  Matrix5x2 K = Matrix5x2::Zero();
  void step(const DiscreteSystem& d, const Vector2& u, const Vector2& z) {
    const Matrix2x5 C = KalmanFilter::C();
    x = d.Ad * x + d.Bd * u;
    P = d.Ad * P * d.Ad.transpose() + Q;
    const Matrix2 S = C * P * C.transpose() + R;
    K = P * C.transpose() * S.inverse();
    const Matrix5 I_KC = Matrix5::Identity() - K * C;
    P = I_KC * P * I_KC.transpose() + K * R * K.transpose();
    x += K * (z - C * x);
  }
};

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

}  // namespace

// At 5 m/s the recursion reaches a fixed point, at 3 m/s a 2-cycle (both after some 5000 steps); from then on
// P and K are replayed, and every bit of x, P and K stays that of the recomputed filter, across a change of
// speed too.
TEST_CASE("the replayed covariance of a settled filter is bit for bit the recomputed one (5 and 3 m/s)") {
  const StateSpace ss(BicycleParameters::benchmark());
  const double dt = 0.001;
  const Matrix5 Q = process_noise(1.0, dt);
  const Matrix2 R = measurement_noise(1e-3);
  KalmanFilter kf(Q, R);
  RecomputedFilter ref{Q, Matrix5::Identity(), R};
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (const double v : {5.0, 3.0}) {
    const DiscreteSystem d = discretize_zoh(ss.A(v), ss.B(), dt);
    int mismatches = 0, replayed_steps = 0;
    for (int k = 0; k < 12000; ++k) {
      const Vector2 u(0.0, noise(rng));
      const Vector2 z(kf.x()(kYaw), noise(rng));
      kf.predict(d.Ad, d.Bd, u);
      kf.update(z);
      ref.step(d, u, z);
      if (!same_bits(kf.x(), ref.x) || !same_bits(kf.P(), ref.P) || !same_bits(kf.gain(), ref.K))
        ++mismatches;
      if (kf.covariance_replayed()) ++replayed_steps;
    }
    CAPTURE(v);
    CHECK(mismatches == 0);
    CHECK(replayed_steps > 4000);
  }
}
