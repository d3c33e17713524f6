#include "bikesim/sim/physical_rig.hpp"

#include <algorithm>
#include <cmath>

namespace bikesim::sim {

PhysicalRig::PhysicalRig(const VirtualRigConfig& cfg)
    : cfg_(cfg),
      steering_(cfg.steering),
      drive_(cfg.drive),
      torque_sensor_(cfg.torque_sensor, cfg.seed),
      steer_encoder_(cfg.steer_encoder.counts_per_rev),
      rear_encoder_(cfg.rear_wheel),
      rollers_(cfg.speed_profile) {
  const double ratio = cfg.sub_step_rate_hz / std::max(cfg.torque_sensor.adc_rate_hz, 1.0);
  adc_every_sub_steps_ = static_cast<std::uint64_t>(std::max(1.0, std::nearbyint(ratio)));
  reset();
}

void PhysicalRig::reset() {
  steering_.reset(cfg_.steering.initial_steer_rad, cfg_.steering.initial_steer_rate_radps);
  drive_.disable();
  torque_sensor_.reset(cfg_.seed);
  rear_encoder_.reset();
  sub_step_count_ = 0;
  adc_phase_ = 0;
  time_ns_ = cfg_.start_time_ns;
  truth_ = PhysicalTruth{};
  truth_.steering = steering_.state();
  truth_.roller_speed_mps = rollers_.speed_mps(0.0);
  sample_ = SensorSample{};
  // The first samples describe the initial state (the ADC has converted once).
  torque_sensor_.sample(steering_.state().sensor_torque_Nm);
  sample_encoders(0.0, true);
}

void PhysicalRig::set_steer_state(double angle_rad, double rate_radps) {
  steering_.reset(angle_rad, rate_radps);
  truth_.steering = steering_.state();
  if (drive_.enabled()) drive_.enable(rate_radps);
  sample_encoders(0.0, false);
}

double PhysicalRig::elapsed_s() const { return static_cast<double>(time_ns_ - cfg_.start_time_ns) * 1e-9; }

void PhysicalRig::advance(std::uint64_t period_ns, double rider_torque_Nm) {
  if (period_ns == 0) return;
  if (!std::isfinite(rider_torque_Nm)) rider_torque_Nm = 0.0;
  const double period_s = static_cast<double>(period_ns) * 1e-9;
  const auto n =
      static_cast<std::uint64_t>(std::max(1.0, std::ceil(period_s * cfg_.sub_step_rate_hz - 1e-9)));
  const double h = period_s / static_cast<double>(n);
  const double half_h_per_radius = 0.5 * h / cfg_.rear_wheel.wheel_radius_m;
  double t = elapsed_s();
  double v_before = rollers_.speed_mps(t);
  double motor_torque = 0.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    motor_torque = drive_.update(steering_.state().motor_rate_radps, h);
    steering_.step(rider_torque_Nm, motor_torque, h);
    t += h;
    const double v_after = rollers_.speed_mps(t);
    truth_.rear_wheel_angle_rad += (v_before + v_after) * half_h_per_radius;  // trapezoid: exact for ramps
    v_before = v_after;
    ++sub_step_count_;
    if (++adc_phase_ == adc_every_sub_steps_) {  // every adc_every_sub_steps_-th sub-step
      adc_phase_ = 0;
      torque_sensor_.sample(steering_.state().sensor_torque_Nm);
    }
  }
  time_ns_ += period_ns;
  truth_.steering = steering_.state();
  truth_.rider_torque_Nm = rider_torque_Nm;
  truth_.roller_speed_mps = v_before;
  truth_.beyond_end_stop = steering_.beyond_end_stop();
  sample_.drive_torque_Nm = motor_torque;
  sample_encoders(period_s, true);
}

void PhysicalRig::sample_encoders(double period_s, bool sample_wheel) {
  const auto& s = steering_.state();
  sample_.time_ns = time_ns_;
  sample_.steer_torque_Nm = torque_sensor_.reading_Nm();
  sample_.torque_adc_counts = torque_sensor_.last_counts();
  sample_.torque_saturated = torque_sensor_.saturated();
  const double steer = cfg_.steer_encoder.location == SteerEncoderConfig::Location::kMotorSide
                           ? s.motor_angle_rad
                           : s.upper_angle_rad;
  sample_.steer_counts = steer_encoder_.counts(steer);
  sample_.steer_angle_rad = steer_encoder_.angle_rad(sample_.steer_counts);
  sample_.drive_rate_radps = s.motor_rate_radps;
  if (sample_wheel) rear_encoder_.sample(truth_.rear_wheel_angle_rad, period_s);
  sample_.rear_wheel_counts = rear_encoder_.counts();
  sample_.rear_wheel_angle_rad = rear_encoder_.angle_rad();
  sample_.speed_mps = rear_encoder_.speed_mps();
}

}  // namespace bikesim::sim
