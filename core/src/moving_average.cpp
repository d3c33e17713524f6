#include "bikesim/core/moving_average.hpp"

#include <algorithm>

namespace bikesim::core {

MovingAverage::MovingAverage(int samples) : size_(static_cast<std::size_t>(std::clamp(samples, 1, 16))) {}

void MovingAverage::reset() {
  window_.fill(0.0);
  next_ = filled_ = 0;
  sum_ = 0.0;
}

double MovingAverage::update(double value) {
  if (filled_ == size_) {
    sum_ -= window_[next_];
  } else {
    ++filled_;
  }
  window_[next_] = value;
  sum_ += value;
  next_ = next_ + 1 == size_ ? 0 : next_ + 1;  // next_ < size_: the wrap without an integer division
  return sum_ / static_cast<double>(filled_);
}

}  // namespace bikesim::core
