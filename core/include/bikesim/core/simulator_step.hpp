#pragma once
// One iteration of Algorithm 1 of the seed (section 4), as a deterministic, allocation-free call:
//   1-2: v^- <- v^+, x^- <- x^+            (kept inside)
//   3:   measurements T_S, delta_pi, v_pi   (StepInput)
//   4-5: T_delta from eq. 3-4, u = [T_phi, T_delta]
//   6:   v^+ <- v_pi (the caller passes the speed to use: measured or fixed)
//   7:   Kalman predict with Ad(v^+), Bd(v^+) and update with z = [psi^-, delta_pi] (eq. 5)
//   8-9: the steer-rate command delta'^+ (clamped to the configured rate and acceleration limits)
// plus the explicit integration of the rear contact (x_p, y_p) of the extended state.
#include <limits>

#include "bikesim/core/discretization.hpp"
#include "bikesim/core/haptic_law.hpp"
#include "bikesim/core/kalman_filter.hpp"
#include "bikesim/core/kinematics.hpp"
#include "bikesim/core/state_space.hpp"
#include "bikesim/core/units.hpp"

namespace bikesim::core {

struct SimulatorConfig {
  double dt_s = 0.001;                          // loop period, 1 kHz (seed section 3)
  double upper_assembly_inertia_kgm2 = 0.0413;  // physical upper assembly (rig-facts.md)
  KalmanNoise noise{};
  // Ad, Bd are recomputed when |v - v_discretized| > this (0: at every change).
  double speed_epsilon_mps = 0.0;
  // The model's speed v^+ follows the input speed only in steps: it is replaced when the input differs from
  // it by at least this much, and then A(v), Ad, Bd are recomputed (0: every change). The firmware used 0.1
  // m/s (rig-facts.md).
  double speed_quantum_mps = 0.0;
  HapticLaw haptic_law = HapticLaw::kEq3;      // haptic_law.hpp; fixed for the object's life
  double full_assembly_inertia_kgm2 = 0.0828;  // torque-ratio: the full steering assembly (rig-facts.md)
  double max_motor_torque_Nm = 10.78;  // kinematic-torque: clamp of the motor command (motor full scale)
  double max_steer_rate_radps = 300.0 * kRadPerDeg;  // firmware clamp (rig-facts.md)
  double max_steer_accel_radps2 = 2000.0;            // limit of the command's change per cycle
  int prime_steps = 3000;  // covariance priming at reset, 3 s at 1 kHz (rig-facts.md)
};

struct StepInput {
  double sensor_torque_Nm = 0.0;        // T_S,pi
  double steer_angle_rad = 0.0;         // delta_pi
  double speed_mps = 0.0;               // v^+ to use this cycle (v_pi, or a fixed speed)
  double roll_torque_Nm = 0.0;          // T_phi (perturbation; 0 in the paper)
  double steer_torque_offset_Nm = 0.0;  // added to T_delta (steer-torque perturbation)
  double motor_torque_Nm = 0.0;         // the drive's torque actual (torque-ratio law)
};

struct StepOutput {
  Vector5 x;                        // x^+
  Vector2 u;                        // [T_phi, T_delta] used
  double speed_mps;                 // v^+
  double steer_rate_command_radps;  // clamped delta'^+
  bool command_limited;             // the clamp was active
  double motor_torque_command_Nm;   // kinematic-torque: the motor's torque command (clamped); else 0
  RearContact rear_contact;         // x_p, y_p
};

class SimulatorStep {
 public:
  SimulatorStep(const BicycleParameters& p, const SimulatorConfig& cfg);

  // Sets x^+ = x0, v^+ = v0, P = I, primes the covariance, and zeroes the rear contact and command.
  void reset(const Vector5& x0, double v0_mps);

  // Sets x^+ = x0 and v^+ = v0 but keeps the (primed) covariance: RT-safe, no priming loop.
  void reset_state(const Vector5& x0, double v0_mps);

  const StepOutput& step(const StepInput& in);

  [[nodiscard]] const StepOutput& last() const { return out_; }
  [[nodiscard]] const StateSpace& model() const { return ss_; }
  [[nodiscard]] const SimulatorConfig& config() const { return cfg_; }
  [[nodiscard]] const KalmanFilter& filter() const { return kf_; }
  [[nodiscard]] const DiscreteSystem& discrete() const { return disc_; }

 private:
  void ensure_discretized(double v);
  [[nodiscard]] double model_speed(double v_in) const;
  [[nodiscard]] double rider_torque(const StepInput& in, const Vector5& x_prior) const;
  const StepOutput& step_kinematic(const StepInput& in, double v);
  void finish_command(double wanted);
  void set_A_prev(double v);

  StateSpace ss_;
  SimulatorConfig cfg_;
  KalmanFilter kf_;
  DiscreteSystem disc_{};
  double v_discretized_ = -1.0;
  bool discretized_ = false;
  Matrix5 A_prev_;                                              // A(v^-)
  double v_A_prev_ = std::numeric_limits<double>::quiet_NaN();  // the v of A_prev_
  StepOutput out_{};
};

}  // namespace bikesim::core
