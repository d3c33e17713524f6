#pragma once
// Rear-contact kinematics (x_p' = v cos psi, y_p' = v sin psi; explicit integration, seed section 3) and
// the rear-frame pitch from the front-wheel ground-contact constraint (Newton-Raphson, seed section 3).
#include <cmath>

#include "bikesim/core/bicycle_parameters.hpp"

namespace bikesim::core {

struct RearContact {
  double x_m = 0.0;
  double y_m = 0.0;
};

// One explicit (forward Euler) step with the yaw at the start of the step.
[[nodiscard]] inline RearContact integrate_rear_contact(RearContact p, double v_mps, double yaw_rad,
                                                        double dt_s);

// Geometry of Moore (2012): d1 = cR (rear offset), d2 = ls (steer axis length), d3 = cF (front offset).
struct MooreGeometry {
  double rR, rF, d1, d2, d3;
  [[nodiscard]] static MooreGeometry from_benchmark(const BicycleParameters& p);
};

// Pitch convention of benchmark.json -> pitch (Moore 2012 / oliverlee/bicycle): body-fixed z-x-y rotation
// [0, roll, pitch]; at roll = steer = 0 the pitch equals lambda. f(pitch; roll, steer) is the vertical
// component of the vector from the rear to the front contact point.
class PitchSolver {
 public:
  explicit PitchSolver(const MooreGeometry& g, int max_iterations = 8, double tolerance = 1e-13);

  [[nodiscard]] double constraint(double pitch, double roll, double steer) const;
  [[nodiscard]] double constraint_derivative(double pitch, double roll, double steer) const;

  struct Result {
    double pitch_rad;
    int iterations;
    bool converged;
  };
  // Newton-Raphson from `guess` (warm start: the previous pitch), at most max_iterations.
  [[nodiscard]] Result solve(double roll, double steer, double guess) const;

 private:
  MooreGeometry g_;
  int max_iterations_;
  double tolerance_;
};

inline RearContact integrate_rear_contact(RearContact p, double v_mps, double yaw_rad, double dt_s) {
  p.x_m += v_mps * std::cos(yaw_rad) * dt_s;
  p.y_m += v_mps * std::sin(yaw_rad) * dt_s;
  return p;
}

}  // namespace bikesim::core
