#pragma once
// Configuration of the simulated physical rig (hal/sim takes it; [rig.virtual] of the config file fills it).
// Plain structs with defaults; every field carries its unit in its name. The allowed ranges are the config
// schema's (config/src/schema_virtual_rig.cpp); check_virtual_rig() (rig_checks.hpp) makes the checks of
// several fields. Defaults: tests/reference/rig-facts.md (TU Delft rig, oliverlee/phobos Sep 2017) unless a
// comment says otherwise.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "bikesim/core/foaw_estimator.hpp"
#include "bikesim/core/units.hpp"

namespace bikesim::config {

using core::kPi;

// The inertias of the steering assembly (upper and motor side): the schema's one range of both, > 0 (the
// dynamics divide by them).
inline constexpr double kInertiaMinKgm2 = 1e-6;
inline constexpr double kInertiaMaxKgm2 = 10.0;

// The steering shaft: motor side (rotor + lower shaft) and upper assembly (handlebar, stem, shaft above the
// sensor).
struct SteeringAssemblyConfig {
  enum class Coupling : std::uint8_t {
    kSpring,  // "spring": the inline torque sensor is a torsional spring-damper between the two inertias
    kRigid,   // "rigid": one inertia (upper + motor side); the sensor reads the internal torque from the
              // dynamics
  };
  Coupling coupling = Coupling::kSpring;
  // Upper assembly about the steer axis, physical (rig-facts.md).
  double upper_inertia_kgm2 = 0.0413;
  // Motor side = full steering assembly 0.0828 (rig-facts.md) minus the upper assembly.
  double motor_side_inertia_kgm2 = 0.0828 - 0.0413;
  // Torsional stiffness of the inline sensor (spring coupling only).
  // 3000 N m/rad puts the upper assembly's mode against a held motor side at sqrt(k/I_u) = 270 rad/s (43 Hz).
  double sensor_stiffness_Nm_per_rad = 3000.0;
  // Damping in parallel with the sensor's stiffness (spring coupling only).
  // 6.7 N m s/rad = damping ratio 0.3 of that mode; with the 20 kHz sub-step h*c*(1/I_u + 1/I_m) = 0.016 << 2
  // (explicit damping term stable with a wide margin).
  double sensor_damping_Nms_per_rad = 6.7;
  // Viscous bearing friction on the motor side.
  double bearing_friction_Nms_per_rad = 0.0;
  // Mechanical end-stop: |steer| beyond this engages a stiff spring-damper on the motor side.
  double end_stop_angle_rad = 60.0 * kPi / 180.0;
  // End-stop spring and damper.
  double end_stop_stiffness_Nm_per_rad = 2000.0;
  double end_stop_damping_Nms_per_rad = 5.0;
  // Initial handlebar angle and rate (both inertias at rest relative to each other).
  double initial_steer_rad = 0.0;
  double initial_steer_rate_radps = 0.0;
};

// The servo drive in velocity mode.
//
// Gains: the rig facts give "proportional 0.415, integral 6.243 (drive units)". The drive's internal scaling
// is not published, so the absolute values cannot be converted. Documented assumption: both gains share the
// same scale and the integral acts on the error integrated in seconds, so their ratio is unit free: integral
// time Tn = Kp/Ki = 0.415/6.243 s = 66.5 ms (a PI zero at 15.0 rad/s). We keep that ratio and choose the
// absolute scale from the requirement that the shaft tracks the rate command within a few ms: Kp = 80 N
// m/(rad/s) gives a velocity-loop bandwidth Kp/I_total = 80/0.0828 = 966 rad/s (time constant 1.0 ms, behind
// the 1.6 ms of the 100 Hz command filter); Ki = Kp/Tn = 80 * 6.243/0.415 = 1203 N m/rad. The loop feeds back
// the motor-side velocity (collocated, so the sensor's spring mode cannot destabilize it); explicit sub-step
// margin Kp*h/I_m = 0.1 at 20 kHz.
struct DriveConfig {
  // First-order low-pass on the velocity command (analog reference on the original rig). 0 = off.
  double command_lowpass_hz = 100.0;
  // PI gains of the velocity loop.
  double proportional_gain_Nm_per_radps = 80.0;
  double integral_gain_Nm_per_rad = 80.0 * 6.243 / 0.415;
  // Torque limit = motor full scale (rig-facts.md).
  double torque_limit_Nm = 10.78;
  // Velocity command clamp inside the drive (its maximum speed).
  double max_velocity_radps = 20.0;
  // Quick stop: velocity command 0 with the full torque limit until |rate| < threshold for quick_stop_hold_s
  // (the twist oscillation of the sensor spring decays, then the shaft is left at rest), then disable;
  // disable anyway after the timeout.
  double quick_stop_rate_threshold_radps = 0.01;
  double quick_stop_hold_s = 0.05;
  double quick_stop_timeout_s = 0.5;
  // Set by the config loader from [simulator] haptic_law (not a key): torque mode (CiA 402 cyclic synchronous
  // torque) applies the commanded torque, clamped to torque_limit_Nm, instead of running the velocity loop.
  bool torque_mode = false;
};

// Inline steer torque sensor read by a 12-bit ADC: T = (adc - zero) * full_scale / 2^(bits-1) (rig-facts.md).
struct TorqueSensorConfig {
  // Half range (rig-facts: MAX ~ 43 N m).
  double full_scale_Nm = 43.0;
  // ADC resolution.
  int adc_bits = 12;
  // ADC counts at zero torque (rig-facts: 2042-2047).
  int adc_zero_counts = 2047;
  // ADC sampling rate and moving-average length (rig-facts: 10 kHz, 5 samples).
  // The ADC samples on the sub-step grid: the effective rate is sub_step_rate_hz / round(sub_step_rate_hz /
  // adc_rate_hz).
  double adc_rate_hz = 10000.0;
  int average_samples = 5;
  // Gaussian noise added to each ADC sample (before quantization), seeded.
  double torque_noise_std_Nm = 0.02;
  // Constant offset of the reading (e.g. a zero that drifted).
  double torque_offset_Nm = 0.0;
  // +1: the reading is eq. 2's T_S; -1: the sensor is wired inverted (as the original rig's, rig-facts.md
  // "Sign").
  int sign = 1;
};

struct SteerEncoderConfig {
  enum class Location : std::uint8_t { kMotorSide, kUpperAssembly };  // "motor_side" | "upper_assembly"
  // Counts per revolution (rig-facts.md).
  std::int64_t counts_per_rev = 152000;
  Location location = Location::kMotorSide;
};

struct RearWheelEncoderConfig {
  enum class Estimator : std::uint8_t {
    kFoaw,        // "foaw": end-fit first-order adaptive window (Janabi-Sharifi, Hayward, Chen 2000)
    kDifference,  // "difference": counts difference over one cycle
  };
  // Counts per rear-wheel revolution: 48 lines x 4 edges x 6 roller ratio (rig-facts.md).
  std::int64_t counts_per_rev = 1152;
  // Rear-wheel radius rR of the benchmark bicycle (Meijaard 2007, Table 1).
  double wheel_radius_m = 0.3;
  Estimator estimator = Estimator::kFoaw;
  // FOAW window length in samples (rig-facts: 32; at most kMaxFoawWindow) and allowed error in counts
  // (rig-facts: 3).
  //
  int foaw_window_samples = 32;
  double foaw_error_counts = 3.0;
  // "end" (the line through the newest and the oldest sample of the window) or "best" (least-squares slope,
  // as the firmware's FOAW, rig-facts.md). Then a moving average over this many estimates (1: none; firmware
  // 5).
  bool foaw_best_fit = false;
  int average_samples = 1;
};

using core::kMaxFoawWindow;  // the estimator's own limit (core/foaw_estimator.hpp)
inline constexpr std::size_t kMaxSpeedTablePoints = 64;

// Speed of the rollers (= rear-wheel surface speed).
struct SpeedProfileConfig {
  enum class Kind : std::uint8_t { kConstant, kRamp, kTable };  // "constant" | "ramp" | "table"
  struct Point {
    double t_s = 0.0;
    double v_mps = 0.0;
  };
  Kind kind = Kind::kConstant;
  // kConstant.
  double constant_mps = 5.0;
  // kRamp: v0 until ramp_start_s, linear to v1 over ramp_duration_s, v1 after.
  double ramp_v0_mps = 0.0;
  double ramp_v1_mps = 5.0;
  double ramp_start_s = 0.0;
  double ramp_duration_s = 1.0;
  // kTable: points with strictly increasing t_s (linear interpolation, held constant
  // outside). 1..kMaxSpeedTablePoints points, |v| <= 20.
  std::array<Point, kMaxSpeedTablePoints> table{};
  std::size_t table_size = 0;
};

// The balance rider keeps one sample a millisecond (at lower loop rates one a cycle): 1.023 s of delay at
// most.
inline constexpr std::size_t kMaxRiderDelaySamples = 1024;

struct RiderConfig {
  enum class Kind : std::uint8_t {
    kHandsOff,
    kTorqueScript,
    kBalance
  };  // "hands-off" | "torque-script" | "balance"
  Kind kind = Kind::kHandsOff;

  // kTorqueScript: a CSV with a header row; time column `t_s` and the torque column named here. Empty column
  // = "T_Nm" if present, else "T_delta_Nm" (the fig3a log format). Linear interpolation, 0 before the first /
  // after the last row.
  std::string torque_script_path;
  std::string torque_script_column;
  double torque_script_scale = 1.0;  // multiplies the column.

  // kBalance: T = roll_gain*phi_d + roll_rate_gain*phidot_d - steer_rate_damping*deltadot_handlebar, where
  // phi_d, phidot_d are the virtual roll angle and rate seen `delay_s` earlier (ring buffer, fixed maximum)
  // and deltadot_handlebar the handlebar's own rate (arm damping, no delay). Defaults tuned against the
  // closed loop through the rig (VirtualRig + core::SimulatorStep) at 3 m/s, benchmark bicycle: a grid over
  // roll gain {10..50}, rate gain {20..60}, damping {2..8} at delays 0.05 and 0.1 s; these keep |phi| < 6 deg
  // for 60 s from phi0 = 5 deg with delays 0..0.05 s and fail from about 0.07 s
  // (tests/sim/test_closed_loop.cpp). Note that the loop recovers only 1/(1 + I_u B_dd) = 0.85 of the rider's
  // torque (eq. 4 omits B u), which these gains include.
  //
  double balance_delay_s = 0.05;
  double balance_roll_gain_Nm_per_rad = 30.0;
  double balance_roll_rate_gain_Nm_per_radps = 60.0;
  double balance_steer_rate_damping_Nm_per_radps = 5.0;
  double balance_torque_limit_Nm = 30.0;
};

struct VirtualRigConfig {
  // Seed of every random source (torque-sensor noise). Same seed -> bit-identical runs.
  std::uint64_t seed = 1;
  // Internal integration rate between 1 ms cycles (semi-implicit Euler).
  double sub_step_rate_hz = 20000.0;
  // Virtual clock at start (RigMeasurement::sample_time_ns).
  std::uint64_t start_time_ns = 0;
  SteeringAssemblyConfig steering{};
  DriveConfig drive{};
  TorqueSensorConfig torque_sensor{};
  SteerEncoderConfig steer_encoder{};
  RearWheelEncoderConfig rear_wheel{};
  SpeedProfileConfig speed_profile{};
  RiderConfig rider{};
};

}  // namespace bikesim::config
