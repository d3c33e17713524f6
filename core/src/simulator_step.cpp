#include "bikesim/core/simulator_step.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "bikesim/core/virtual_torque.hpp"

namespace bikesim::core {

SimulatorStep::SimulatorStep(const BicycleParameters& p, const SimulatorConfig& cfg)
    : ss_(p),
      cfg_(cfg),
      kf_(process_noise(cfg.noise.q, cfg.dt_s), measurement_noise(cfg.noise.r)),
      A_prev_(Matrix5::Zero()) {
  reset(Vector5::Zero(), 0.0);
}

void SimulatorStep::ensure_discretized(double v) {
  if (discretized_ && std::abs(v - v_discretized_) <= cfg_.speed_epsilon_mps) return;
  disc_ = discretize_zoh(ss_.A(v), ss_.B(), cfg_.dt_s);
  v_discretized_ = v;
  discretized_ = true;
}

void SimulatorStep::set_A_prev(double v) {
  // A(v) is a pure function of v: at an unchanged speed (bit for bit) the previous one is kept, not rebuilt.
  if (std::bit_cast<std::uint64_t>(v) == std::bit_cast<std::uint64_t>(v_A_prev_)) return;
  A_prev_ = ss_.A(v);
  v_A_prev_ = v;
}

double SimulatorStep::model_speed(double v_in) const {
  // The firmware re-discretized only when v had changed by its quantum (rig-facts.md): hold v^- until then.
  if (cfg_.speed_quantum_mps <= 0.0 || !std::isfinite(v_in)) return v_in;
  return std::abs(v_in - out_.speed_mps) >= cfg_.speed_quantum_mps ? v_in : out_.speed_mps;
}

void SimulatorStep::reset(const Vector5& x0, double v0_mps) {
  kf_.reset(x0);
  ensure_discretized(v0_mps);
  kf_.prime_covariance(disc_.Ad, cfg_.prime_steps);
  set_A_prev(v0_mps);
  out_ = StepOutput{x0, Vector2::Zero(), v0_mps, 0.0, false, 0.0, RearContact{}};
}

void SimulatorStep::reset_state(const Vector5& x0, double v0_mps) {
  kf_.set_state(x0);
  ensure_discretized(v0_mps);
  set_A_prev(v0_mps);
  out_ = StepOutput{x0, Vector2::Zero(), v0_mps, 0.0, false, 0.0, RearContact{}};
}

double SimulatorStep::rider_torque(const StepInput& in, const Vector5& x_prior) const {
  switch (cfg_.haptic_law) {
    case HapticLaw::kTorqueRatio:
      return torque_ratio_steer_torque(in.sensor_torque_Nm, in.motor_torque_Nm,
                                       cfg_.full_assembly_inertia_kgm2, cfg_.upper_assembly_inertia_kgm2);
    case HapticLaw::kZeroInput: return 0.0;
    case HapticLaw::kEq3:
    case HapticLaw::kKinematicTorque: break;
  }
  // Lines 4-5 of Algorithm 1: eq. 3-4 with A(v^-) and x^-.
  return virtual_steer_torque(A_prev_.row(kSteerRate), x_prior, cfg_.upper_assembly_inertia_kgm2,
                              in.sensor_torque_Nm);
}

void SimulatorStep::finish_command(double wanted) {
  // Lines 8-9: the steer-rate command delta'^+, within the rate limit and the acceleration limit per cycle.
  const double max_change = cfg_.max_steer_accel_radps2 * cfg_.dt_s;
  const double previous = out_.steer_rate_command_radps;
  double command = std::clamp(wanted, -cfg_.max_steer_rate_radps, cfg_.max_steer_rate_radps);
  command = std::clamp(command, previous - max_change, previous + max_change);
  out_.steer_rate_command_radps = command;
  out_.command_limited = command != wanted;
}

const StepOutput& SimulatorStep::step_kinematic(const StepInput& in, double v) {
  // The static equations with T_phi = 0 (haptic_law.hpp): the steer is the handlebar's, roll follows from it.
  const CanonicalMatrices& m = ss_.matrices();
  const double g = ss_.parameters().g;
  const double roll_per_steer = static_roll_per_steer(m.K0, m.K2, g, v);
  const Vector5 x_prior = kf_.x();
  const double steer = in.steer_angle_rad;
  const double steer_rate = (steer - x_prior(kSteer)) / cfg_.dt_s;
  Vector5 x;
  x << 0.0, roll_per_steer * steer, steer, roll_per_steer * steer_rate, steer_rate;
  x(kYaw) = x_prior(kYaw) + cfg_.dt_s * ss_.A(v).row(kYaw).dot(x);
  const double steer_torque = static_steer_stiffness_Nm_per_rad(m.K0, m.K2, g, v) * steer;
  kf_.set_state(x);
  out_.rear_contact = integrate_rear_contact(out_.rear_contact, v, x_prior(kYaw), cfg_.dt_s);
  out_.x = x;
  out_.u = Vector2(in.roll_torque_Nm, steer_torque);
  out_.speed_mps = v;
  const double wanted =
      -steer_torque + in.steer_torque_offset_Nm;  // T_m = -T_delta, plus a perturbation pulse
  out_.motor_torque_command_Nm = std::clamp(wanted, -cfg_.max_motor_torque_Nm, cfg_.max_motor_torque_Nm);
  out_.steer_rate_command_radps = 0.0;
  out_.command_limited = out_.motor_torque_command_Nm != wanted;
  return out_;
}

const StepOutput& SimulatorStep::step(const StepInput& in) {
  const double v = model_speed(in.speed_mps);
  if (cfg_.haptic_law == HapticLaw::kKinematicTorque) return step_kinematic(in, v);

  // Algorithm 1, lines 1-2: v^- and x^- are the previous cycle's v^+ and x^+.
  const Vector5 x_prior = kf_.x();
  const double yaw_prior = x_prior(kYaw);

  // Lines 4-5: the rider's virtual steer torque (the configured haptic law), then u = [T_phi, T_delta].
  const Vector2 u(in.roll_torque_Nm, rider_torque(in, x_prior) + in.steer_torque_offset_Nm);

  // Line 6-7: v^+ and the Kalman predict/update of eq. 5 with z = [psi^-, delta_pi].
  ensure_discretized(v);
  kf_.predict(disc_.Ad, disc_.Bd, u);
  kf_.update(Vector2(yaw_prior, in.steer_angle_rad));
  set_A_prev(v);

  finish_command(kf_.x()(kSteerRate));
  // Extended state: explicit integration of the rear contact with the yaw at the start of the step.
  out_.rear_contact = integrate_rear_contact(out_.rear_contact, v, yaw_prior, cfg_.dt_s);
  out_.x = kf_.x();
  out_.u = u;
  out_.speed_mps = v;
  out_.motor_torque_command_Nm = 0.0;
  return out_;
}

}  // namespace bikesim::core
