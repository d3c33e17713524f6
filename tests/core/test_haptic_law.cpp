#include <doctest/doctest.h>

#include <cmath>

#include "bikesim/core/haptic_law.hpp"
#include "bikesim/core/simulator_step.hpp"
#include "bikesim/core/units.hpp"

using namespace bikesim::core;

namespace {
constexpr double kDeg = bikesim::core::kRadPerDeg;

SimulatorStep make_step(HapticLaw law, double quantum_mps = 0.0) {
  SimulatorConfig cfg;
  cfg.haptic_law = law;
  cfg.speed_quantum_mps = quantum_mps;
  cfg.prime_steps = 10;
  SimulatorStep step(BicycleParameters::benchmark(), cfg);
  Vector5 x0;
  x0 << 0.0, 5.0 * kDeg, 3.0 * kDeg, 1.0 * kDeg, -2.0 * kDeg;
  step.reset(x0, 5.0);
  return step;
}
}  // namespace

TEST_CASE("haptic law torque-ratio: T_delta = T_k + (I_full/I_upper)(T_k - T_m) with T_k = -T_S (Sep 2017)") {
  SimulatorStep step = make_step(HapticLaw::kTorqueRatio);
  StepInput in;
  in.sensor_torque_Nm = 0.7;
  in.motor_torque_Nm = -0.2;
  in.steer_angle_rad = 3.0 * kDeg;
  in.speed_mps = 5.0;
  const StepOutput& out = step.step(in);
  const double t_k = -0.7;
  CHECK(out.u(kSteerTorque) == doctest::Approx(t_k + 0.0828 / 0.0413 * (t_k - (-0.2))).epsilon(1e-14));
  CHECK(out.motor_torque_command_Nm == 0.0);  // velocity mode
  CHECK(out.steer_rate_command_radps != 0.0);
}

TEST_CASE("haptic law zero-input: the rider's torque is ignored, perturbations still act") {
  SimulatorStep step = make_step(HapticLaw::kZeroInput);
  StepInput in;
  in.sensor_torque_Nm = 3.0;
  in.steer_angle_rad = 3.0 * kDeg;
  in.speed_mps = 5.0;
  CHECK(step.step(in).u(kSteerTorque) == 0.0);
  in.steer_torque_offset_Nm = 0.5;
  CHECK(step.step(in).u(kSteerTorque) == 0.5);
}

TEST_CASE("haptic law kinematic-torque: (g K0 + v^2 K2)[phi delta] = [0 T_delta], motor T_m = -T_delta") {
  SimulatorStep step = make_step(HapticLaw::kKinematicTorque);
  const CanonicalMatrices& m = step.model().matrices();
  const double v = 5.0, delta = 4.0 * kDeg;
  StepInput in;
  in.steer_angle_rad = delta;
  in.speed_mps = v;
  in.sensor_torque_Nm = 2.0;  // ignored by this law
  const StepOutput& out = step.step(in);
  // Independent check: solve the static equations for [phi, T_delta] given delta.
  const Matrix2 K = 9.81 * m.K0 + v * v * m.K2;
  const double phi = -K(0, 1) * delta / K(0, 0);
  CHECK(K(0, 0) * phi + K(0, 1) * delta == doctest::Approx(0.0).scale(1.0));
  CHECK(out.x(kRoll) == doctest::Approx(phi).epsilon(1e-12));
  CHECK(out.x(kSteer) == delta);
  CHECK(out.u(kSteerTorque) == doctest::Approx(K(1, 0) * phi + K(1, 1) * delta).epsilon(1e-12));
  CHECK(out.motor_torque_command_Nm == doctest::Approx(-out.u(kSteerTorque)).epsilon(1e-14));
  CHECK(out.steer_rate_command_radps == 0.0);
  // The command is clamped to the motor's full scale.
  in.steer_angle_rad = 40.0 * kDeg;
  in.speed_mps = 9.0;
  const StepOutput& big = step.step(in);
  CHECK(std::abs(big.motor_torque_command_Nm) <= 10.78);
}

TEST_CASE("speed_quantum_mps: the model's speed changes only in steps of the quantum (firmware: 0.1 m/s)") {
  SimulatorStep step = make_step(HapticLaw::kEq3, 0.1);
  StepInput in;
  in.steer_angle_rad = 3.0 * kDeg;
  in.speed_mps = 5.05;
  CHECK(step.step(in).speed_mps == 5.0);  // |5.05 - 5.0| < 0.1: held
  in.speed_mps = 4.93;
  CHECK(step.step(in).speed_mps == 5.0);
  in.speed_mps = 5.12;
  CHECK(step.step(in).speed_mps == 5.12);  // changed by >= 0.1: follows
  SimulatorStep every = make_step(HapticLaw::kEq3, 0.0);
  in.speed_mps = 5.05;
  CHECK(every.step(in).speed_mps == 5.05);
}

#include "bikesim/core/torque_calibration.hpp"

TEST_CASE("torque calibration math: the zero's mean and spread, and the sign from T_S = -I_m delta''") {
  std::vector<double> torque, steer;
  for (int i = 0; i < 1000; ++i) {
    torque.push_back(0.3 + ((i % 2) ? 0.01 : -0.01));
    steer.push_back(1e-4 * (i % 3));
  }
  const TorqueZeroEstimate z = estimate_torque_zero(torque, steer);
  CHECK(z.mean_Nm == doctest::Approx(0.3));
  CHECK(z.std_Nm == doctest::Approx(0.01).epsilon(0.01));
  CHECK(z.steer_range_rad == doctest::Approx(2e-4));

  // A twist delta = A sin(w t): delta'' = -A w^2 sin(w t); the free motor side gives T_S = -I_m delta''.
  const double dt = 0.001, A = 0.2, w = 2.0 * kPi * 1.5, I_m = 0.0415;
  std::vector<double> t_s, delta;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * dt;
    delta.push_back(A * std::sin(w * t));
    t_s.push_back(-I_m * (-A * w * w * std::sin(w * t)));
  }
  const TorqueSignEstimate good = estimate_torque_sign(t_s, delta, dt, 20);
  CHECK(good.agrees_with_eq2());
  CHECK(good.slope_kgm2 == doctest::Approx(-I_m).epsilon(0.02));
  CHECK(good.correlation < -0.99);
  for (double& v : t_s) v = -v;  // an inverted sensor
  const TorqueSignEstimate inverted = estimate_torque_sign(t_s, delta, dt, 20);
  CHECK_FALSE(inverted.agrees_with_eq2());
  CHECK(inverted.slope_kgm2 == doctest::Approx(I_m).epsilon(0.02));
}
