#pragma once
// The physical rig as a simulation (no I/O): steering assembly, drive velocity loop, torque sensor + ADC,
// steer encoder, rollers and rear-wheel encoder, integrated with sub-steps (semi-implicit Euler, >= 10 kHz)
// between loop cycles. Sensors are sampled at the end of each advance(): the ADC on the sub-step grid
// (rig-facts: 10 kHz, 5-sample mean), the encoders once per advance (the loop's sampling instant).
#include <cstdint>

#include "bikesim/sim/drive_velocity_loop.hpp"
#include "bikesim/sim/encoders.hpp"
#include "bikesim/sim/rollers.hpp"
#include "bikesim/sim/steering_assembly.hpp"
#include "bikesim/sim/torque_sensor.hpp"
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

// What the sensors show at the current time.
struct SensorSample {
  std::uint64_t time_ns = 0;
  double steer_torque_Nm = 0.0;  // T_S reading (ADC, averaged)
  int torque_adc_counts = 0;     // last conversion
  bool torque_saturated = false;
  std::int64_t steer_counts = 0;
  double steer_angle_rad = 0.0;   // quantized
  double drive_rate_radps = 0.0;  // the drive's velocity actual (motor side)
  double drive_torque_Nm = 0.0;   // the drive's torque actual (last sub-step)
  std::int64_t rear_wheel_counts = 0;
  double rear_wheel_angle_rad = 0.0;  // quantized
  double speed_mps = 0.0;             // estimated from the rear-wheel encoder
};

// The true (unquantized) physical values, for tests and recordings.
struct PhysicalTruth {
  SteeringState steering{};
  double rider_torque_Nm = 0.0;
  double roller_speed_mps = 0.0;
  double rear_wheel_angle_rad = 0.0;
  bool beyond_end_stop = false;
};

class PhysicalRig {
 public:
  explicit PhysicalRig(const VirtualRigConfig& cfg);

  // Back to the configured initial state, the clock at start_time_ns, noise reseeded; the drive disabled.
  void reset();
  // Moves the handlebar (both inertias) to an angle and rate without twist (not RT; e.g. to match a model's
  // x0).
  void set_steer_state(double angle_rad, double rate_radps);

  // Advances by period_ns with the rider's torque held constant; samples the sensors at the end.
  void advance(std::uint64_t period_ns, double rider_torque_Nm);

  [[nodiscard]] const SensorSample& sensors() const { return sample_; }
  [[nodiscard]] const PhysicalTruth& truth() const { return truth_; }
  [[nodiscard]] std::uint64_t time_ns() const { return time_ns_; }
  // Seconds since start_time_ns.
  [[nodiscard]] double elapsed_s() const;
  [[nodiscard]] std::uint64_t sub_steps() const { return sub_step_count_; }

  DriveVelocityLoop& drive() { return drive_; }
  [[nodiscard]] const DriveVelocityLoop& drive() const { return drive_; }
  [[nodiscard]] const VirtualRigConfig& config() const { return cfg_; }

 private:
  // sample_wheel: take a rear-wheel sample (period 0 = the first one, no speed yet).
  void sample_encoders(double period_s, bool sample_wheel);

  VirtualRigConfig cfg_;
  SteeringAssembly steering_;
  DriveVelocityLoop drive_;
  TorqueSensor torque_sensor_;
  SteerEncoder steer_encoder_;
  RearWheelEncoder rear_encoder_;
  Rollers rollers_;
  std::uint64_t adc_every_sub_steps_ = 2;
  std::uint64_t sub_step_count_ = 0;
  std::uint64_t adc_phase_ =
      0;  // sub_step_count_ % adc_every_sub_steps_, kept without a division per sub-step
  std::uint64_t time_ns_ = 0;
  SensorSample sample_{};
  PhysicalTruth truth_{};
};

}  // namespace bikesim::sim
