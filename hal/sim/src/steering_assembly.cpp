#include "bikesim/sim/steering_assembly.hpp"

#include <algorithm>
#include <cmath>

namespace bikesim::sim {

SteeringAssembly::SteeringAssembly(const SteeringAssemblyConfig& cfg)
    : cfg_(cfg),
      inv_upper_inertia_(1.0 / cfg.upper_inertia_kgm2),
      inv_motor_inertia_(1.0 / cfg.motor_side_inertia_kgm2),
      inv_rigid_inertia_(1.0 / (cfg.upper_inertia_kgm2 + cfg.motor_side_inertia_kgm2)) {
  reset(cfg.initial_steer_rad, cfg.initial_steer_rate_radps);
}

void SteeringAssembly::reset(double angle_rad, double rate_radps) {
  s_ = SteeringState{};
  s_.upper_angle_rad = s_.motor_angle_rad = angle_rad;
  s_.upper_rate_radps = s_.motor_rate_radps = rate_radps;
}

bool SteeringAssembly::beyond_end_stop() const {
  return std::abs(s_.motor_angle_rad) > cfg_.end_stop_angle_rad;
}

}  // namespace bikesim::sim
