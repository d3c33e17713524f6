#include "bikesim/can/can_rig.hpp"

namespace bikesim::can {

double WheelSpeedEstimator::add(std::int64_t count, std::uint64_t t_ns) {
  const std::uint32_t cap = window_ + 1;
  counts_[head_] = count;
  times_[head_] = t_ns;
  head_ = (head_ + 1) % cap;
  if (n_ < cap) ++n_;
  if (n_ < 2) {
    rate_ = 0.0;
    return rate_;
  }
  const std::uint32_t newest = (head_ + cap - 1) % cap;
  const std::uint32_t oldest = (head_ + cap - n_) % cap;
  const std::uint64_t dt = times_[newest] - times_[oldest];
  rate_ = dt > 0 ? static_cast<double>(counts_[newest] - counts_[oldest]) * 1e9 / static_cast<double>(dt) : 0.0;
  return rate_;
}

}  // namespace bikesim::can
