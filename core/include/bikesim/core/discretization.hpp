#pragma once
// Exact zero-order hold: [[Ad, Bd], [0, I]] = exp(T [[A, B], [0, 0]]).
// The matrix exponential is a scaling-and-squaring Pade(13) approximant (Higham 2005,
// SIAM J. Matrix Anal. Appl. 26(4):1179-1193, Algorithm 2.3) on fixed-size matrices: no allocation.
#include "bikesim/core/types.hpp"

namespace bikesim::core {

[[nodiscard]] Matrix7 matrix_exponential(const Matrix7& X);

struct DiscreteSystem {
  Matrix5 Ad;
  Matrix5x2 Bd;
};

[[nodiscard]] DiscreteSystem discretize_zoh(const Matrix5& A, const Matrix5x2& B, double dt);

}  // namespace bikesim::core
