#pragma once
// The rear-wheel speed estimator both rig backends use (hal/sim's encoder model and hal/can's CanRig): pure
// math, no allocation after construction.
#include <array>
#include <cstddef>

namespace bikesim::core {

// The longest FOAW window (samples) the estimator keeps; longer requests are clamped to it.
inline constexpr std::size_t kMaxFoawWindow = 64;

// End-fit first-order adaptive window (Janabi-Sharifi, Hayward, Chen, IEEE Trans. Control Syst. Technol.
// 8(6), 2000), as in the original firmware (rig-facts.md: 32 samples, 3 counts, 1 ms). For window lengths n =
// 1, 2, ... it fits the line through the newest sample y_0 and y_n (slope (y_0 - y_n) / (n T)) and keeps the
// longest n for which every sample in between lies within +-d of that line; the estimate is that slope. On a
// constant-rate input quantized to whole counts (floor: q = y - f, f in [0, 1)) the line through two
// quantized samples stays within 1 count of every quantized sample between them, so with d >= 1 the full
// window (N - 1 intervals) is used and |slope error| = |f_n - f_0| / ((N - 1) T) < 1 count / ((N - 1) T).
// Best fit (`best_fit = true`, the firmware's variant, same paper): the slope of window n is the
// least-squares slope over its n + 1 samples, and the window fits when every sample lies within +-d of that
// least-squares line.
class FoawEstimator {
 public:
  FoawEstimator(int window_samples, double error_bound, bool best_fit = false);
  void reset();
  // Adds a position sample taken `period_s` after the previous one; returns the velocity (position units /
  // s).
  double update(double position, double period_s);
  [[nodiscard]] double velocity() const { return velocity_; }
  [[nodiscard]] int last_window() const { return last_window_; }

 private:
  [[nodiscard]] double at(std::size_t age) const;  // age 0 = newest
  [[nodiscard]] double end_fit(const double* newest, double period_s);
  [[nodiscard]] double best_fit(const double* newest, double period_s);
  bool best_fit_;
  std::array<double, 2 * kMaxFoawWindow> buffer_{};  // mirrored ring (see foaw_estimator.cpp)
  std::size_t capacity_;
  std::size_t newest_ = 0;
  std::size_t size_ = 0;
  double error_bound_;
  double velocity_ = 0.0;
  int last_window_ = 0;
};

}  // namespace bikesim::core
