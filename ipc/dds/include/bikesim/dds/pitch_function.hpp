#pragma once
// Adapter: the lead's Newton-Raphson PitchSolver (core/kinematics.hpp) as the publisher's PitchFunction.
// Header-only so bikesim_dds does not link core; the daemon (which links bikesim_core) calls it.
#include "bikesim/core/kinematics.hpp"
#include "bikesim/dds/pose_publisher.hpp"

namespace bikesim::dds {

// Warm-started with the previous pitch; keeps the guess when Newton does not converge.
[[nodiscard]] inline PitchFunction make_pitch_function(core::PitchSolver solver) {
  return [solver](double roll_rad, double steer_rad, double guess_rad) {
    const auto result = solver.solve(roll_rad, steer_rad, guess_rad);
    return result.converged ? result.pitch_rad : guess_rad;
  };
}

}  // namespace bikesim::dds
