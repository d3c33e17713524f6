#pragma once
// Fixed-size Eigen types of the model (docs/design.md §3). State x = [psi, phi, delta, phidot, deltadot],
// input u = [T_phi, T_delta], measurement z = [psi (pseudo), delta].
#include <Eigen/Core>

namespace bikesim::core {

using Matrix2 = Eigen::Matrix2d;
using Vector2 = Eigen::Vector2d;
using Vector4 = Eigen::Vector4d;
using Matrix4 = Eigen::Matrix4d;
using Vector5 = Eigen::Matrix<double, 5, 1>;
using Matrix5 = Eigen::Matrix<double, 5, 5>;
using Matrix5x2 = Eigen::Matrix<double, 5, 2>;
using Matrix2x5 = Eigen::Matrix<double, 2, 5>;
using Matrix7 = Eigen::Matrix<double, 7, 7>;

// Indices into the 5-state vector x.
enum StateIndex : int { kYaw = 0, kRoll = 1, kSteer = 2, kRollRate = 3, kSteerRate = 4 };
// Indices into the input vector u.
enum InputIndex : int { kRollTorque = 0, kSteerTorque = 1 };

}  // namespace bikesim::core
