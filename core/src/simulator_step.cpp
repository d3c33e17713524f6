#include "bikesim/core/simulator_step.hpp"

#include <algorithm>
#include <cmath>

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

void SimulatorStep::reset(const Vector5& x0, double v0_mps) {
  kf_.reset(x0);
  ensure_discretized(v0_mps);
  kf_.prime_covariance(disc_.Ad, cfg_.prime_steps);
  A_prev_ = ss_.A(v0_mps);
  out_ = StepOutput{x0, Vector2::Zero(), v0_mps, 0.0, false, RearContact{}};
}

void SimulatorStep::reset_state(const Vector5& x0, double v0_mps) {
  kf_.set_state(x0);
  ensure_discretized(v0_mps);
  A_prev_ = ss_.A(v0_mps);
  out_ = StepOutput{x0, Vector2::Zero(), v0_mps, 0.0, false, RearContact{}};
}

const StepOutput& SimulatorStep::step(const StepInput& in) {
  // Algorithm 1, lines 1-2: v^- and x^- are the previous cycle's v^+ and x^+.
  const Vector5 x_prior = kf_.x();
  const double yaw_prior = x_prior(kYaw);

  // Lines 4-5: the rider's virtual steer torque from eq. 3-4 with A(v^-), then u = [T_phi, T_delta].
  const double steer_torque = virtual_steer_torque(A_prev_.row(kSteerRate), x_prior,
                                                   cfg_.upper_assembly_inertia_kgm2, in.sensor_torque_Nm) +
                              in.steer_torque_offset_Nm;
  const Vector2 u(in.roll_torque_Nm, steer_torque);

  // Line 6-7: v^+ and the Kalman predict/update of eq. 5 with z = [psi^-, delta_pi].
  const double v = in.speed_mps;
  ensure_discretized(v);
  kf_.predict(disc_.Ad, disc_.Bd, u);
  kf_.update(Vector2(yaw_prior, in.steer_angle_rad));
  A_prev_ = ss_.A(v);

  // Lines 8-9: the steer-rate command delta'^+, within the rate limit and the acceleration limit per cycle.
  const double wanted = kf_.x()(kSteerRate);
  const double max_change = cfg_.max_steer_accel_radps2 * cfg_.dt_s;
  const double previous = out_.steer_rate_command_radps;
  double command = std::clamp(wanted, -cfg_.max_steer_rate_radps, cfg_.max_steer_rate_radps);
  command = std::clamp(command, previous - max_change, previous + max_change);

  // Extended state: explicit integration of the rear contact with the yaw at the start of the step.
  out_.rear_contact = integrate_rear_contact(out_.rear_contact, v, yaw_prior, cfg_.dt_s);
  out_.x = kf_.x();
  out_.u = u;
  out_.speed_mps = v;
  out_.steer_rate_command_radps = command;
  out_.command_limited = command != wanted;
  return out_;
}

}  // namespace bikesim::core
