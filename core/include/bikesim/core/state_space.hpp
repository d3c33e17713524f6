#pragma once
// Eq. 1 of the seed: x' = A(v) x + B u with x = [psi, phi, delta, phidot, deltadot], u = [T_phi, T_delta].
// Rows 2-5 from the canonical matrices; the yaw row psi' = (v delta + c delta') cos(lambda) / w
// (docs/design.md §3).
#include "bikesim/core/bicycle_parameters.hpp"
#include "bikesim/core/canonical_matrices.hpp"
#include "bikesim/core/types.hpp"

namespace bikesim::core {

class StateSpace {
 public:
  explicit StateSpace(const BicycleParameters& p);

  [[nodiscard]] Matrix5 A(double v) const;
  [[nodiscard]] const Matrix5x2& B() const { return B_; }
  // The 4x4 roll/steer system [phi, delta, phidot, deltadot] used for stability analysis.
  [[nodiscard]] Matrix4 A_roll_steer(double v) const;
  [[nodiscard]] const CanonicalMatrices& matrices() const { return m_; }
  [[nodiscard]] const BicycleParameters& parameters() const { return p_; }

 private:
  BicycleParameters p_;
  CanonicalMatrices m_;
  Matrix2 M_inv_;
  Matrix5x2 B_;
};

}  // namespace bikesim::core
