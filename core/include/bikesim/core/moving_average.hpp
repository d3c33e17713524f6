#pragma once
// A fixed-size moving average (no allocation); both rig backends smooth the FOAW speed estimate with it.
#include <array>
#include <cstddef>

namespace bikesim::core {

// A moving average over the last n values (1..16; 1 = pass-through), as the firmware after its FOAW (n = 5).
class MovingAverage {
 public:
  explicit MovingAverage(int samples);
  void reset();
  double update(double value);

 private:
  std::array<double, 16> window_{};
  std::size_t size_, next_ = 0, filled_ = 0;
  double sum_ = 0.0;
};

}  // namespace bikesim::core
