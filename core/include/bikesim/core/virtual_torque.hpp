#pragma once
// Eq. 3-4 of the seed: the rider's steer torque on the virtual bicycle,
//   T_delta = I_delta_u * delta''^-  -  T_S,   delta''^- = [0 0 0 0 1] (A(v^-) x^- + B u^-)
// where the upper assembly (handlebar, stem, shaft above the torque sensor) obeys T_delta + T_S = I_delta_u
// delta'' (eq. 2). Eq. 4 of the paper writes A(v^-) x^-; the B u term is zero there because T_phi = 0 and the
// paper's formulation does not feed T_delta back; we follow the paper and use A(v^-) x^- only. The other
// laws: haptic_law.hpp.
#include "bikesim/core/haptic_law.hpp"

namespace bikesim::core {

// `A_steer_row` is the last row of A(v^-).
[[nodiscard]] inline double virtual_steer_torque(const Eigen::Matrix<double, 1, 5>& A_steer_row,
                                                 const Vector5& x_prior, double upper_assembly_inertia_kgm2,
                                                 double sensor_torque_Nm) {
  return eq3_steer_torque(A_steer_row, x_prior, upper_assembly_inertia_kgm2, sensor_torque_Nm);
}

}  // namespace bikesim::core
