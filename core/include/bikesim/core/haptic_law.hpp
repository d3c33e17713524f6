#pragma once
// The haptic laws: how the rider's steer torque T_delta on the virtual bicycle (and, in torque mode,
// the motor's torque) follows from the measurements. Pure functions; the choice is
// `[simulator] haptic_law`, fixed for a run.
//
// eq3: T_delta = I [A(v^-) x^-]_5 - T_S (seed eq. 3-4; velocity mode).
// torque-ratio: T_delta = T_k + (I_full / I_upper) (T_k - T_m), T_k = -T_S (oliverlee/phobos,
//   September 2017 firmware; T_k is the firmware's sensor value, which has the opposite sign to
//   eq. 2's T_S, rig-facts.md "Sign"; T_m the drive's torque actual; velocity mode).
// kinematic-torque: (g K0 + v^2 K2) [phi delta]^T = [0 T_delta]^T, so
//   T_delta = (K11 - K01 K10 / K00) delta and the motor commands T_m = -T_delta
//   (phobos projects/src/haptic.cc, Handlebar0; torque mode).
// zero-input: T_delta = 0, the rider's torque is ignored (phobos zero-input program; velocity mode).
#include <cstdint>

#include "bikesim/core/types.hpp"

namespace bikesim::core {

enum class HapticLaw : std::uint8_t { kEq3, kTorqueRatio, kKinematicTorque, kZeroInput };

// Whether the law drives the motor in torque mode (else the steer-rate command of Algorithm 1, velocity
// mode).
[[nodiscard]] constexpr bool needs_torque_mode(HapticLaw law) { return law == HapticLaw::kKinematicTorque; }

// Eq. 3-4: `A_steer_row` is the last row of A(v^-).
[[nodiscard]] inline double eq3_steer_torque(const Eigen::Matrix<double, 1, 5>& A_steer_row,
                                             const Vector5& x_prior, double inertia_kgm2,
                                             double sensor_torque_Nm) {
  return inertia_kgm2 * A_steer_row.dot(x_prior) - sensor_torque_Nm;
}

// The September 2017 law, with T_S in eq. 2's sign (T_k = -T_S).
[[nodiscard]] inline double torque_ratio_steer_torque(double sensor_torque_Nm, double motor_torque_Nm,
                                                      double full_inertia_kgm2, double upper_inertia_kgm2) {
  const double t_k = -sensor_torque_Nm;
  return t_k + full_inertia_kgm2 / upper_inertia_kgm2 * (t_k - motor_torque_Nm);
}

// The static steer stiffness K11 - K01 K10 / K00 of K = g K0 + v^2 K2, roll eliminated with T_phi = 0 [N
// m/rad].
[[nodiscard]] inline double static_steer_stiffness_Nm_per_rad(const Matrix2& K0, const Matrix2& K2, double g,
                                                              double v_mps) {
  const Matrix2 K = g * K0 + v_mps * v_mps * K2;
  return K(1, 1) - K(0, 1) * K(1, 0) / K(0, 0);
}

// The roll that balances a steer angle in the static equations (first row with T_phi = 0): phi = -K01/K00
// delta.
[[nodiscard]] inline double static_roll_per_steer(const Matrix2& K0, const Matrix2& K2, double g,
                                                  double v_mps) {
  const Matrix2 K = g * K0 + v_mps * v_mps * K2;
  return -K(0, 1) / K(0, 0);
}

}  // namespace bikesim::core
