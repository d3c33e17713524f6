#pragma once
// The Whipple model alone (no rig, no filter): x_{k+1} = Ad x_k + Bd u_k, exact for piecewise-constant u.
// This is the paper's Fig. 3b "Whipple simulation".
#include "bikesim/core/discretization.hpp"
#include "bikesim/core/kinematics.hpp"
#include "bikesim/core/state_space.hpp"

namespace bikesim::core {

class WhippleIntegrator {
 public:
  WhippleIntegrator(const BicycleParameters& p, double v_mps, double dt_s, const Vector5& x0);

  void step(const Vector2& u = Vector2::Zero());

  [[nodiscard]] const Vector5& x() const { return x_; }
  [[nodiscard]] const RearContact& rear_contact() const { return rear_; }
  [[nodiscard]] double speed_mps() const { return v_; }

 private:
  DiscreteSystem disc_;
  double v_;
  double dt_;
  Vector5 x_;
  RearContact rear_{};
};

}  // namespace bikesim::core
