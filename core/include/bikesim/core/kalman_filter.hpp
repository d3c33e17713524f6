#pragma once
// Time-varying Kalman filter of eq. 5 of the seed: predict with Ad(v+), Bd(v+), then update with
// z = [psi^- (pseudo-measurement: the model's previous yaw), delta_pi]; P is propagated every step.
// With Ad, Q and R fixed, the covariance recursion P -> P' is a pure function of P; once it has reached a
// fixed point or a 2-cycle (bit for bit: P_k == P_{k-2}, after some thousands of steps at one speed), its P,
// K repeat exactly, so they are replayed from the last two steps instead of recomputed (the same bits, about
// 2 k instructions less a step).
#include "bikesim/core/types.hpp"

namespace bikesim::core {

// Noise settings of the original firmware (reference/rig-facts.md, oliverlee/phobos):
// Q = q (0.1 deg)^2 Q0(dt), R = r diag(0.1, 0.008) pi/180 (not squared).
struct KalmanNoise {
  double q = 1.0;     // process-noise scale (1 in the paper-era log, 10 in Sep 2017)
  double r = 1.0e-3;  // measurement-noise scale (1/1000 in the paper-era log, 1 in Sep 2017)
};

[[nodiscard]] Matrix5 process_noise(double q, double dt);
[[nodiscard]] Matrix2 measurement_noise(double r);

class KalmanFilter {
 public:
  KalmanFilter(const Matrix5& Q, const Matrix2& R, const Vector5& x0 = Vector5::Zero(),
               const Matrix5& P0 = Matrix5::Identity());

  // x^{+|-} = Ad x + Bd u; P = Ad P Ad' + Q.
  void predict(const Matrix5& Ad, const Matrix5x2& Bd, const Vector2& u);
  // x^+ = x^{+|-} + K (z - C x^{+|-}); K = P C' (C P C' + R)^-1; P = (I - K C) P (I - K C)' + K R K' (Joseph
  // form).
  void update(const Vector2& z);
  // Runs the covariance recursion alone `steps` times (the firmware "primes" the filter for 3 s).
  void prime_covariance(const Matrix5& Ad, int steps);

  void reset(const Vector5& x0, const Matrix5& P0 = Matrix5::Identity());
  void set_state(const Vector5& x) { x_ = x; }

  [[nodiscard]] const Vector5& x() const { return x_; }
  [[nodiscard]] const Matrix5& P() const { return P_; }
  [[nodiscard]] const Matrix5x2& gain() const { return K_; }
  // The covariance recursion repeats bit for bit and P, K are replayed (see the top of this file).
  [[nodiscard]] bool covariance_replayed() const { return replaying_; }
  // C selects yaw and steer.
  [[nodiscard]] static Matrix2x5 C();

 private:
  void propagate_covariance(const Matrix5& Ad);
  void compute_gain_and_correct_covariance();
  // One step of the covariance recursion, split as predict/update call it: replayed once it repeats.
  void covariance_prior(const Matrix5& Ad);
  void covariance_posterior();
  void forget_covariance_cycle() { same_ad_steps_ = 0, replaying_ = false, prior_done_ = false; }

  // The last two steps of the recursion (prior P, posterior P, gain), all with Ad_seen_.
  struct CovarianceStep {
    Matrix5 P_prior, P_post;
    Matrix5x2 K;
  };
  CovarianceStep steps_[2];
  int newest_ = 0;           // index into steps_ of the last step
  int same_ad_steps_ = 0;    // consecutive complete steps with Ad_seen_, from one P with no reset in between
  bool replaying_ = false;   // P_k == P_{k-2}: the steps now alternate between steps_[0] and steps_[1]
  bool prior_done_ = false;  // covariance_prior ran and covariance_posterior has not yet
  Matrix5 Ad_seen_ = Matrix5::Zero();

  Matrix5 Q_;
  Matrix2 R_;
  Vector5 x_;
  Matrix5 P_;
  Matrix5x2 K_ = Matrix5x2::Zero();
};

}  // namespace bikesim::core
