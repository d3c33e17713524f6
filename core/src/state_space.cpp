#include "bikesim/core/state_space.hpp"

#include <Eigen/LU>
#include <cmath>

namespace bikesim::core {

StateSpace::StateSpace(const BicycleParameters& p)
    : p_(p), m_(canonical_matrices(p)), M_inv_(m_.M.inverse()), B_(Matrix5x2::Zero()) {
  B_.bottomRows<2>() = M_inv_;  // B = [0; M^-1] (docs/design.md §3)
}

Matrix5 StateSpace::A(double v) const {
  Matrix5 A = Matrix5::Zero();
  const double cl = std::cos(p_.lambda);
  // Yaw row: psi' = (v delta + c delta') cos(lambda) / w.
  A(kYaw, kSteer) = v * cl / p_.w;
  A(kYaw, kSteerRate) = p_.c * cl / p_.w;
  A(kRoll, kRollRate) = 1.0;
  A(kSteer, kSteerRate) = 1.0;
  A.block<2, 2>(3, 1) = -M_inv_ * (p_.g * m_.K0 + v * v * m_.K2);
  A.block<2, 2>(3, 3) = -M_inv_ * (v * m_.C1);
  return A;
}

Matrix4 StateSpace::A_roll_steer(double v) const { return A(v).bottomRightCorner<4, 4>(); }

}  // namespace bikesim::core
