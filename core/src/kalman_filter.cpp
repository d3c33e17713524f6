#include "bikesim/core/kalman_filter.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstring>

#include "bikesim/core/units.hpp"

namespace bikesim::core {

Matrix5 process_noise(double q, double dt) {
  // Q = q (0.1 deg)^2 Q0(dt): white-noise acceleration on roll and steer, white-noise rate on yaw
  // (rig-facts.md).
  const double scale = q * (0.1 * kRadPerDeg) * (0.1 * kRadPerDeg);
  const double dt2 = dt * dt / 2.0, dt3 = dt * dt * dt / 3.0;
  Matrix5 Q0;
  Q0 << dt, 0, 0, 0, 0,   //
      0, dt, 0, dt2, 0,   //
      0, 0, dt, 0, dt2,   //
      0, dt2, 0, dt3, 0,  //
      0, 0, dt2, 0, dt3;
  return scale * Q0;
}

Matrix2 measurement_noise(double r) {
  // R = r diag(0.1, 0.008) pi/180, as written in the firmware (not squared; rig-facts.md).
  return (r * kRadPerDeg * Vector2(0.1, 0.008)).asDiagonal();
}

KalmanFilter::KalmanFilter(const Matrix5& Q, const Matrix2& R, const Vector5& x0, const Matrix5& P0)
    : Q_(Q), R_(R), x_(x0), P_(P0) {}

Matrix2x5 KalmanFilter::C() {
  Matrix2x5 C = Matrix2x5::Zero();
  C(0, kYaw) = 1.0;
  C(1, kSteer) = 1.0;
  return C;
}

void KalmanFilter::reset(const Vector5& x0, const Matrix5& P0) {
  x_ = x0;
  P_ = P0;
  K_.setZero();
  forget_covariance_cycle();
}

void KalmanFilter::propagate_covariance(const Matrix5& Ad) { P_ = Ad * P_ * Ad.transpose() + Q_; }

void KalmanFilter::compute_gain_and_correct_covariance() {
  const Matrix2x5 C = KalmanFilter::C();
  const Matrix2 S = C * P_ * C.transpose() + R_;
  K_ = P_ * C.transpose() * S.inverse();
  const Matrix5 I_KC = Matrix5::Identity() - K_ * C;
  // Joseph form keeps P symmetric positive definite in floating point.
  P_ = I_KC * P_ * I_KC.transpose() + K_ * R_ * K_.transpose();
}

void KalmanFilter::covariance_prior(const Matrix5& Ad) {
  // A step that is not predict-then-update, or another Ad (bit for bit: -0.0 is not 0.0), starts the count
  // again.
  // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): the bits are what is compared, on purpose
  if (prior_done_ || std::memcmp(Ad.data(), Ad_seen_.data(), sizeof(Matrix5)) != 0) {
    forget_covariance_cycle();
    Ad_seen_ = Ad;
  }
  prior_done_ = true;
  if (replaying_) {
    P_ = steps_[newest_ ^ 1].P_prior;
    return;
  }
  propagate_covariance(Ad);
}

void KalmanFilter::covariance_posterior() {
  if (!prior_done_) {  // update without predict: P moved on by another path
    forget_covariance_cycle();
    compute_gain_and_correct_covariance();
    return;
  }
  prior_done_ = false;
  const int older = newest_ ^ 1;
  if (replaying_) {
    P_ = steps_[older].P_post;
    K_ = steps_[older].K;
    newest_ = older;
    return;
  }
  const Matrix5 P_prior = P_;
  compute_gain_and_correct_covariance();
  // P_k == P_{k-2} with the same Ad in steps k-1 and k: P_{k+1} = f(P_k) = f(P_{k-2}) = P_{k-1}, and so on.
  ++same_ad_steps_;
  // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit-for-bit, as above
  if (same_ad_steps_ >= 3 && std::memcmp(P_.data(), steps_[older].P_post.data(), sizeof(Matrix5)) == 0) {
    replaying_ = true;
  }
  steps_[older] = {P_prior, P_, K_};
  newest_ = older;
}

void KalmanFilter::predict(const Matrix5& Ad, const Matrix5x2& Bd, const Vector2& u) {
  x_ = Ad * x_ + Bd * u;
  covariance_prior(Ad);
}

void KalmanFilter::update(const Vector2& z) {
  covariance_posterior();
  x_ += K_ * (z - C() * x_);
}

void KalmanFilter::prime_covariance(const Matrix5& Ad, int steps) {
  for (int i = 0; i < steps; ++i) {
    covariance_prior(Ad);
    covariance_posterior();
  }
}

}  // namespace bikesim::core
