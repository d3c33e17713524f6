#pragma once
// Time-varying Kalman filter of eq. 5 of the seed: predict with Ad(v+), Bd(v+), then update with
// z = [psi^- (pseudo-measurement: the model's previous yaw), delta_pi]; P is propagated every step.
#include "bikesim/core/types.hpp"

namespace bikesim::core {

// Noise settings of the original firmware (reference/rig-facts.md, oliverlee/phobos):
// Q = q (0.1 deg)^2 Q0(dt), R = r diag(0.1, 0.008) pi/180 (not squared).
struct KalmanNoise {
  double q = 1.0;      // process-noise scale (1 in the paper-era log, 10 in Sep 2017)
  double r = 1.0e-3;   // measurement-noise scale (1/1000 in the paper-era log, 1 in Sep 2017)
};

[[nodiscard]] Matrix5 process_noise(double q, double dt);
[[nodiscard]] Matrix2 measurement_noise(double r);

class KalmanFilter {
 public:
  KalmanFilter(const Matrix5& Q, const Matrix2& R, const Vector5& x0 = Vector5::Zero(),
               const Matrix5& P0 = Matrix5::Identity());

  // x^{+|-} = Ad x + Bd u; P = Ad P Ad' + Q.
  void predict(const Matrix5& Ad, const Matrix5x2& Bd, const Vector2& u);
  // x^+ = x^{+|-} + K (z - C x^{+|-}); K = P C' (C P C' + R)^-1; P = (I - K C) P (I - K C)' + K R K' (Joseph form).
  void update(const Vector2& z);
  // Runs the covariance recursion alone `steps` times (the firmware "primes" the filter for 3 s).
  void prime_covariance(const Matrix5& Ad, int steps);

  void reset(const Vector5& x0, const Matrix5& P0 = Matrix5::Identity());
  void set_state(const Vector5& x) { x_ = x; }

  [[nodiscard]] const Vector5& x() const { return x_; }
  [[nodiscard]] const Matrix5& P() const { return P_; }
  [[nodiscard]] const Matrix5x2& gain() const { return K_; }
  // C selects yaw and steer.
  [[nodiscard]] static Matrix2x5 C();

 private:
  void propagate_covariance(const Matrix5& Ad);
  void compute_gain_and_correct_covariance();

  Matrix5 Q_;
  Matrix2 R_;
  Vector5 x_;
  Matrix5 P_;
  Matrix5x2 K_ = Matrix5x2::Zero();
};

}  // namespace bikesim::core
