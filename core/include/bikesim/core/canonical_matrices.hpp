#pragma once
// M q'' + v C1 q' + (g K0 + v^2 K2) q = f, q = [phi, delta], f = [T_phi, T_delta]
// (Meijaard et al. 2007, eq. A1-A29 of Appendix A; computed from the parameters, never stored).
#include "bikesim/core/bicycle_parameters.hpp"
#include "bikesim/core/types.hpp"

namespace bikesim::core {

struct CanonicalMatrices {
  Matrix2 M;
  Matrix2 C1;
  Matrix2 K0;
  Matrix2 K2;
};

[[nodiscard]] CanonicalMatrices canonical_matrices(const BicycleParameters& p);

}  // namespace bikesim::core
