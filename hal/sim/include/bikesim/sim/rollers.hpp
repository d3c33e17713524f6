#pragma once
// The rollers under the rear wheel: a speed profile v(t) (constant, ramp, or table with linear
// interpolation).
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

class Rollers {
 public:
  explicit Rollers(const SpeedProfileConfig& cfg) : cfg_(cfg) {}
  // Surface speed at time t_s since the start [m/s].
  [[nodiscard]] double speed_mps(double t_s) const;
  [[nodiscard]] const SpeedProfileConfig& config() const { return cfg_; }

 private:
  SpeedProfileConfig cfg_;
};

}  // namespace bikesim::sim
